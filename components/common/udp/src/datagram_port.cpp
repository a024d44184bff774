#include "antiswing/udp/datagram_port.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace antiswing::udp {

std::string format_ipv4(std::uint32_t a) {
  return std::to_string(a >> 24) + "." + std::to_string((a >> 16) & 0xFF) + "." + std::to_string((a >> 8) & 0xFF) +
         "." + std::to_string(a & 0xFF);
}

std::string Endpoint::str() const { return format_ipv4(address) + ":" + std::to_string(port); }

std::optional<std::uint32_t> parse_ipv4(std::string_view s) {
  std::uint32_t out = 0;
  const char* p = s.data();
  const char* end = s.data() + s.size();
  for (int i = 0; i < 4; ++i) {
    unsigned octet = 0;
    const auto r = std::from_chars(p, end, octet);
    if (r.ec != std::errc{} || r.ptr == p || octet > 255 || r.ptr - p > 3) return std::nullopt;
    out = (out << 8) | octet;
    p = r.ptr;
    if (i < 3) {
      if (p == end || *p != '.') return std::nullopt;
      ++p;
    }
  }
  if (p != end) return std::nullopt;
  return out;
}

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& where) {
  throw std::runtime_error("udp: " + what + " " + where + ": " + std::strerror(errno));
}

std::uint32_t address_or_throw(const std::string& s, const char* what) {
  const auto a = parse_ipv4(s);
  if (!a) throw std::runtime_error(std::string("udp: ") + what + " is not an IPv4 address: '" + s + "'");
  return *a;
}

}  // namespace

UdpPort::UdpPort(const UdpOptions& o) : buffer_(std::max<std::size_t>(o.max_datagram_bytes, 16) + 1) {
  const std::uint32_t bind_addr = address_or_throw(o.bind_address, "bind address");
  const std::string where = o.bind_address + ":" + std::to_string(o.port);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) fail("socket", where);
  try {
    const int one = 1;
    if (o.reuse_address && ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one)) != 0)
      fail("SO_REUSEADDR", where);
    // Kernel receive stamps (CLOCK_REALTIME), converted to the steady clock in receive().
    if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof(one)) != 0) fail("SO_TIMESTAMPNS", where);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(o.port);
    a.sin_addr.s_addr = htonl(bind_addr);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) fail("bind", where);
    socklen_t len = sizeof(a);
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) fail("getsockname", where);
    local_ = {ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};

    const std::uint32_t iface = address_or_throw(o.multicast_interface, "multicast interface");
    in_addr ifa{};
    ifa.s_addr = htonl(iface);
    if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &ifa, sizeof(ifa)) != 0) fail("IP_MULTICAST_IF", where);
    const unsigned char ttl = static_cast<unsigned char>(std::clamp(o.multicast_ttl, 0, 255));
    if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl)) != 0) fail("IP_MULTICAST_TTL", where);
    const unsigned char loop = 1;
    if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop)) != 0) fail("IP_MULTICAST_LOOP", where);
    if (!o.multicast_group.empty()) {
      const std::uint32_t group = address_or_throw(o.multicast_group, "multicast group");
      ip_mreq m{};
      m.imr_multiaddr.s_addr = htonl(group);
      m.imr_interface.s_addr = htonl(iface);
      if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof(m)) != 0)
        fail("join " + o.multicast_group + " on", o.multicast_interface);
    }
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

UdpPort::~UdpPort() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {
std::int64_t to_ns(const timespec& ts) { return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec; }
std::int64_t clock_ns(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return to_ns(ts);
}
}  // namespace

std::optional<Datagram> UdpPort::receive() {
  for (;;) {
    sockaddr_in from{};
    iovec iov{buffer_.data(), buffer_.size()};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))] = {};
    msghdr msg{};
    msg.msg_name = &from;
    msg.msg_namelen = sizeof(from);
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_TRUNC | MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      return std::nullopt;  // EAGAIN, or an ICMP error of an earlier send: nothing to read
    }
    Datagram d;
    const auto got = std::min(static_cast<std::size_t>(n), buffer_.size() - 1);
    d.truncated = static_cast<std::size_t>(n) > buffer_.size() - 1;
    d.bytes.assign(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(got));
    d.from = {ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)};
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      const std::int64_t arrived_real = to_ns(ts);
      // The age of the datagram on the realtime clock, subtracted from the steady clock's now
      // (never in the future: a realtime step backwards would otherwise put it there).
      const std::int64_t mono = clock_ns(CLOCK_MONOTONIC);
      const std::int64_t age = std::max<std::int64_t>(0, clock_ns(CLOCK_REALTIME) - arrived_real);
      d.received_ns = mono - age;
    }
    return d;
  }
}

bool UdpPort::send_to(const Endpoint& to, std::span<const std::uint8_t> bytes) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(to.port);
  a.sin_addr.s_addr = htonl(to.address);
  const auto n =
      ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&a), sizeof(a));
  return n == static_cast<ssize_t>(bytes.size());
}

// ---- in memory ------------------------------------------------------------------------

std::unique_ptr<DatagramPort> MemoryNetwork::open(Endpoint local, std::optional<std::uint32_t> group) {
  if (local.port == 0) {
    const auto taken = [&](std::uint16_t p) {
      return std::any_of(ports_.begin(), ports_.end(), [&](const MemoryPort* q) { return q->local_.port == p; });
    };
    while (taken(next_port_)) ++next_port_;
    local.port = next_port_++;
  } else if (!group) {
    for (const auto* q : ports_)
      if (q->local_ == local && !q->group_) throw std::runtime_error("udp: memory endpoint taken: " + local.str());
  }
  auto p = std::make_unique<MemoryPort>(*this, local, group);
  ports_.push_back(p.get());
  return p;
}

void MemoryNetwork::close(MemoryPort* p) { ports_.erase(std::remove(ports_.begin(), ports_.end(), p), ports_.end()); }

bool MemoryNetwork::deliver(const Endpoint& from, const Endpoint& to, std::span<const std::uint8_t> bytes) {
  bool any = false;
  for (auto* p : ports_) {
    const bool match =
        to.is_multicast() ? (p->group_ == to.address && p->local_.port == to.port) : (!p->group_ && p->local_ == to);
    if (!match) continue;
    any = true;
    if (p->queue_.size() >= queue_limit_) {
      ++dropped_;
      continue;
    }
    p->queue_.push_back(Datagram{{bytes.begin(), bytes.end()}, from, false, std::nullopt});
  }
  return any || to.is_multicast();  // unicast to nobody: like ECONNREFUSED
}

std::optional<Datagram> MemoryPort::receive() {
  if (queue_.empty()) return std::nullopt;
  Datagram d = std::move(queue_.front());
  queue_.pop_front();
  return d;
}

}  // namespace antiswing::udp
