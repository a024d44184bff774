#include "antiswing/recording/foxglove_protocol.hpp"

#include <nlohmann/json.hpp>

namespace antiswing::recording {

using nlohmann::json;

FoxgloveServer::FoxgloveServer(FoxgloveOutbox& outbox, FoxgloveServerOptions options, ClientPublishHandler on_publish)
    : outbox_(outbox), options_(std::move(options)), on_publish_(std::move(on_publish)) {}

std::string FoxgloveServer::advertise_json(const std::vector<Channel>& channels) const {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "cdr"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "omgidl"}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::uint32_t FoxgloveServer::add_channel(const std::string& topic, const std::string& schema_name,
                                          const std::string& idl) {
  const auto id = static_cast<std::uint32_t>(channels_.size() + 1);
  channels_.push_back({id, topic, schema_name, idl});
  const std::string adv = advertise_json({channels_.back()});
  for (const auto& [client, _] : clients_) outbox_.send_text(client, adv);
  return id;
}

void FoxgloveServer::publish(std::uint32_t channel, std::uint64_t timestamp_ns, std::span<const std::uint8_t> cdr) {
  std::vector<std::uint8_t> frame;
  for (const auto& [client, c] : clients_) {
    for (const auto& [sub, ch] : c.subscriptions) {
      if (ch != channel) continue;
      frame.assign(1 + 4 + 8, 0);
      frame[0] = 0x01;
      for (int i = 0; i < 4; ++i) frame[1 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(sub >> (8 * i));
      for (int i = 0; i < 8; ++i)
        frame[5 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(timestamp_ns >> (8 * i));
      frame.insert(frame.end(), cdr.begin(), cdr.end());
      outbox_.send_binary(client, frame);
      ++counters_.messages_sent;
    }
  }
}

std::string FoxgloveServer::allowed_list() const {
  std::string s;
  for (const auto& t : options_.client_publish_topics) s += (s.empty() ? "" : ", ") + t;
  return s;
}

void FoxgloveServer::status(ClientId client, int level, const std::string& message) {
  if (level >= 2) ++counters_.malformed;
  outbox_.send_text(client, json{{"op", "status"}, {"level", level}, {"message", message}}.dump());
}

void FoxgloveServer::on_open(ClientId client) {
  clients_[client] = Client{};
  const bool pub = !options_.client_publish_topics.empty();
  json info{{"op", "serverInfo"},
            {"name", options_.name},
            {"capabilities", pub ? json::array({"clientPublish"}) : json::array()},
            {"supportedEncodings", pub ? json::array({"cdr"}) : json::array()},
            {"metadata", json::object()}};
  outbox_.send_text(client, info.dump());
  if (!channels_.empty()) outbox_.send_text(client, advertise_json(channels_));
}

void FoxgloveServer::on_close(ClientId client) { clients_.erase(client); }

std::size_t FoxgloveServer::subscriber_count(std::uint32_t channel) const {
  std::size_t n = 0;
  for (const auto& [_, c] : clients_) {
    for (const auto& [sub, ch] : c.subscriptions) n += ch == channel ? 1 : 0;
  }
  return n;
}

void FoxgloveServer::on_text(ClientId client, const std::string& text) {
  const auto it = clients_.find(client);
  if (it == clients_.end()) return;
  Client& c = it->second;
  const json msg = json::parse(text, nullptr, false);
  if (msg.is_discarded() || !msg.is_object()) return status(client, 2, "malformed message: not a JSON object");
  const auto op_it = msg.find("op");
  if (op_it == msg.end() || !op_it->is_string()) return status(client, 2, "malformed message: no string field 'op'");
  const std::string op = *op_it;
  try {
    if (op == "subscribe") {
      const json& subs = msg.at("subscriptions");
      if (!subs.is_array()) throw std::invalid_argument("'subscriptions' is not an array");
      for (const auto& s : subs) {
        const auto sub = s.at("id").get<std::uint32_t>();
        const auto ch = s.at("channelId").get<std::uint32_t>();
        if (ch == 0 || ch > channels_.size()) {
          status(client, 2, "subscribe: unknown channel " + std::to_string(ch));
          continue;
        }
        if (c.subscriptions.contains(sub)) {
          status(client, 2, "subscribe: subscription id " + std::to_string(sub) + " already in use");
          continue;
        }
        c.subscriptions[sub] = ch;
      }
    } else if (op == "unsubscribe") {
      for (const auto& s : msg.at("subscriptionIds")) {
        const auto sub = s.get<std::uint32_t>();
        if (c.subscriptions.erase(sub) == 0)
          status(client, 1, "unsubscribe: unknown subscription " + std::to_string(sub));
      }
    } else if (op == "advertise") {
      for (const auto& ch : msg.at("channels")) {
        const auto id = ch.at("id").get<std::uint32_t>();
        const auto topic = ch.at("topic").get<std::string>();
        const auto encoding = ch.at("encoding").get<std::string>();
        if (options_.client_publish_topics.empty()) {
          ++counters_.refused_publishes;
          status(client, 2, "client publish is disabled on this server (advertise of '" + topic + "' refused)");
        } else if (!options_.client_publish_topics.contains(topic)) {
          ++counters_.refused_publishes;
          status(client, 2, "client publish on '" + topic + "' is not allowed (allowed: sim/command)");
        } else if (encoding != "cdr") {
          ++counters_.refused_publishes;
          status(client, 2,
                 std::string("client channel on '")
                     .append(topic)
                     .append("': encoding '")
                     .append(encoding)
                     .append("' refused, only cdr"));
        } else {
          c.advertised[id] = topic;
        }
      }
    } else if (op == "unadvertise") {
      for (const auto& id : msg.at("channelIds")) c.advertised.erase(id.get<std::uint32_t>());
    } else {
      status(client, 2, "unsupported op '" + op + "'");
    }
  } catch (const std::exception& e) {
    status(client, 2, "malformed '" + op + "' message: " + e.what());
  }
}

void FoxgloveServer::on_binary(ClientId client, std::span<const std::uint8_t> bytes) {
  const auto it = clients_.find(client);
  if (it == clients_.end()) return;
  if (bytes.size() < 5 || bytes[0] != 0x01) {
    return status(client, 2, "malformed binary message (expected opcode 0x01, channel id, payload)");
  }
  std::uint32_t id = 0;
  for (int i = 0; i < 4; ++i) id |= static_cast<std::uint32_t>(bytes[1 + static_cast<std::size_t>(i)]) << (8 * i);
  const auto ch = it->second.advertised.find(id);
  if (ch == it->second.advertised.end()) {
    ++counters_.refused_publishes;
    return status(client, 2,
                  "client publish on channel " + std::to_string(id) + " refused: not advertised or not allowed");
  }
  const auto error =
      on_publish_ ? on_publish_(ch->second, bytes.subspan(5)) : std::optional<std::string>("no publisher");
  if (error) {
    ++counters_.refused_publishes;
    return status(client, 2, "client publish on '" + ch->second + "' refused: " + *error);
  }
  ++counters_.client_publishes;
}

}  // namespace antiswing::recording
