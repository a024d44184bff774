#pragma once
/// The server side of the Foxglove WebSocket protocol (subprotocol `foxglove.websocket.v1`),
/// without sockets: a transport (node/ws_transport.hpp, or a test double) reports connection
/// events and sends what this class produces through a FoxgloveOutbox.
///
/// Server -> client: serverInfo (on open), advertise (each channel: topic, encoding "cdr",
/// schemaName, schema = the resolved IDL, schemaEncoding "omgidl"), binary Message Data
/// (opcode 0x01, u32 subscription id, u64 timestamp ns, CDR bytes), status (level 0 info,
/// 1 warning, 2 error) for every malformed or refused client message.
/// Client -> server: subscribe / unsubscribe; when client publish is enabled, advertise /
/// unadvertise of client channels on the allowed topics only, and binary Client Message Data
/// (opcode 0x01, u32 client channel id, payload) handed to the ClientPublishHandler.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace antiswing::recording {

using ClientId = std::uint64_t;

/// Where outgoing frames go (the WebSocket transport).
class FoxgloveOutbox {
 public:
  virtual ~FoxgloveOutbox() = default;
  virtual void send_text(ClientId client, const std::string& text) = 0;
  virtual void send_binary(ClientId client, std::span<const std::uint8_t> bytes) = 0;
};

/// What the transport reports.
class WsEvents {
 public:
  virtual ~WsEvents() = default;
  virtual void on_open(ClientId client) = 0;
  virtual void on_close(ClientId client) = 0;
  virtual void on_text(ClientId client, const std::string& text) = 0;
  virtual void on_binary(ClientId client, std::span<const std::uint8_t> bytes) = 0;
};

/// Gets a client publish (topic, CDR bytes with encapsulation header); returns an error text
/// to refuse it (sent back as a status message), nullopt when accepted.
using ClientPublishHandler =
    std::function<std::optional<std::string>(const std::string& topic, std::span<const std::uint8_t> cdr)>;

struct FoxgloveServerOptions {
  std::string name = "antiswing-view";
  /// Topics clients may publish on; empty: client publish disabled (not even advertised).
  std::set<std::string> client_publish_topics;
};

struct FoxgloveCounters {
  std::uint64_t messages_sent = 0;      // binary message frames
  std::uint64_t malformed = 0;          // client messages answered with an error status
  std::uint64_t client_publishes = 0;   // accepted client publishes
  std::uint64_t refused_publishes = 0;  // refused advertise or publish
};

class FoxgloveServer final : public WsEvents {
 public:
  static constexpr const char* kSubprotocol = "foxglove.websocket.v1";

  FoxgloveServer(FoxgloveOutbox& outbox, FoxgloveServerOptions options, ClientPublishHandler on_publish = {});

  /// Adds a channel (advertised to every connected client now and to later ones on open);
  /// returns its id.
  std::uint32_t add_channel(const std::string& topic, const std::string& schema_name, const std::string& idl);
  /// Sends `cdr` to every client subscribed to `channel`.
  void publish(std::uint32_t channel, std::uint64_t timestamp_ns, std::span<const std::uint8_t> cdr);

  void on_open(ClientId client) override;
  void on_close(ClientId client) override;
  void on_text(ClientId client, const std::string& text) override;
  void on_binary(ClientId client, std::span<const std::uint8_t> bytes) override;

  std::size_t client_count() const { return clients_.size(); }
  /// Subscribers of `channel` over all clients.
  std::size_t subscriber_count(std::uint32_t channel) const;
  const FoxgloveCounters& counters() const { return counters_; }

 private:
  struct Channel {
    std::uint32_t id;
    std::string topic, schema_name, schema;
  };
  struct Client {
    std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel id
    std::map<std::uint32_t, std::string> advertised;       // client channel id -> topic
  };
  void status(ClientId client, int level, const std::string& message);
  std::string allowed_list() const;
  std::string advertise_json(const std::vector<Channel>& channels) const;

  FoxgloveOutbox& outbox_;
  FoxgloveServerOptions options_;
  ClientPublishHandler on_publish_;
  std::vector<Channel> channels_;
  std::map<ClientId, Client> clients_;
  FoxgloveCounters counters_;
};

}  // namespace antiswing::recording
