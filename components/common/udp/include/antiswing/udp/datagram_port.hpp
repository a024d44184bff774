#pragma once
/// A small datagram-port interface (the hardware port of the NatNet nodes) with a real UDP
/// implementation and an in-memory one. A node class holds DatagramPort& and never owns a
/// socket; the process main opens UdpPorts, tests and a lockstep runner open MemoryPorts on
/// one MemoryNetwork, so the simulator's emitter and the bridge exchange the same bytes.
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace antiswing::udp {

/// An IPv4 address and port, host byte order.
struct Endpoint {
  std::uint32_t address = 0;
  std::uint16_t port = 0;
  bool operator==(const Endpoint&) const = default;
  bool is_multicast() const { return (address >> 28) == 0xE; }
  bool is_loopback() const { return (address >> 24) == 127; }
  /// "127.0.0.1:1510"
  std::string str() const;
};

/// "a.b.c.d" -> address (host byte order); nullopt if not a dotted IPv4 address.
std::optional<std::uint32_t> parse_ipv4(std::string_view s);
std::string format_ipv4(std::uint32_t address);

struct Datagram {
  std::vector<std::uint8_t> bytes;
  Endpoint from;
  bool truncated = false;  ///< larger than the receive buffer: `bytes` holds its beginning only
  /// When the datagram arrived, ns on the steady clock (runtime::SteadyClock, CLOCK_MONOTONIC):
  /// the kernel's receive stamp for a UdpPort (SO_TIMESTAMPNS), so the time it waited in the
  /// socket buffer for the reader's next poll is not lost. Unset if not known (MemoryPort: the
  /// reader's own time stands for it).
  std::optional<std::int64_t> received_ns;
};

class DatagramPort {
 public:
  virtual ~DatagramPort() = default;
  /// The next waiting datagram, or nullopt at once (never blocks).
  virtual std::optional<Datagram> receive() = 0;
  /// Sends one datagram to `to` (unicast or multicast group); false if it was not sent.
  virtual bool send_to(const Endpoint& to, std::span<const std::uint8_t> bytes) = 0;
  /// The address and port this port is bound to.
  virtual Endpoint local_endpoint() const = 0;
};

/// How a UdpPort is opened.
struct UdpOptions {
  /// Address to bind: a loopback (or interface) address, or the multicast group itself to
  /// receive only that group's datagrams. Never 0.0.0.0 in this project's configurations.
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 0;                         ///< 0: an ephemeral port
  std::string multicast_group;                    ///< join this group on `multicast_interface` (empty: none)
  std::string multicast_interface = "127.0.0.1";  ///< interface address to join on and send multicast from
  int multicast_ttl = 0;                          ///< hops of sent multicast (0: this host only)
  bool reuse_address = false;                     ///< SO_REUSEADDR (several receivers of one group and port)
  std::size_t max_datagram_bytes = 65536;         ///< receive buffer; longer datagrams are flagged truncated
};

/// A non-blocking UDP socket. Throws std::runtime_error ("udp: <what> <address>:<port>: <errno
/// text>") when the socket cannot be created, bound or joined.
class UdpPort final : public DatagramPort {
 public:
  explicit UdpPort(const UdpOptions& options);
  ~UdpPort() override;
  UdpPort(const UdpPort&) = delete;
  UdpPort& operator=(const UdpPort&) = delete;
  std::optional<Datagram> receive() override;
  bool send_to(const Endpoint& to, std::span<const std::uint8_t> bytes) override;
  Endpoint local_endpoint() const override { return local_; }
  /// The socket, for poll(2) or epoll (reading from it directly bypasses receive()'s stamps).
  int native_handle() const { return fd_; }

 private:
  int fd_ = -1;
  Endpoint local_;
  std::vector<std::uint8_t> buffer_;
};

class MemoryPort;

/// An in-memory datagram network: ports bound to endpoints, unicast to the port bound to
/// the destination, multicast to every port that joined the group with that port number.
/// Queues are bounded (like a socket buffer): beyond `queue_limit` datagrams are dropped.
/// The network must outlive its ports.
class MemoryNetwork {
 public:
  explicit MemoryNetwork(std::size_t queue_limit = 1024) : queue_limit_(queue_limit) {}
  /// A port bound to `local` (port 0: an ephemeral one), optionally a member of `group`.
  /// Throws std::runtime_error if the endpoint is taken.
  std::unique_ptr<DatagramPort> open(Endpoint local, std::optional<std::uint32_t> group = std::nullopt);
  std::uint64_t dropped() const { return dropped_; }

 private:
  friend class MemoryPort;
  bool deliver(const Endpoint& from, const Endpoint& to, std::span<const std::uint8_t> bytes);
  void close(MemoryPort* p);
  std::vector<MemoryPort*> ports_;
  std::size_t queue_limit_;
  std::uint16_t next_port_ = 40000;
  std::uint64_t dropped_ = 0;
};

class MemoryPort final : public DatagramPort {
 public:
  MemoryPort(MemoryNetwork& net, Endpoint local, std::optional<std::uint32_t> group)
      : net_(net), local_(local), group_(group) {}
  ~MemoryPort() override { net_.close(this); }
  std::optional<Datagram> receive() override;
  bool send_to(const Endpoint& to, std::span<const std::uint8_t> bytes) override {
    return net_.deliver(local_, to, bytes);
  }
  Endpoint local_endpoint() const override { return local_; }

 private:
  friend class MemoryNetwork;
  MemoryNetwork& net_;
  Endpoint local_;
  std::optional<std::uint32_t> group_;
  std::deque<Datagram> queue_;
};

}  // namespace antiswing::udp
