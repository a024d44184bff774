#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "antiswing/recording/foxglove_protocol.hpp"

namespace antiswing::recording {
namespace {

using nlohmann::json;

struct Outbox final : FoxgloveOutbox {
  void send_text(ClientId c, const std::string& t) override { text[c].push_back(json::parse(t)); }
  void send_binary(ClientId c, std::span<const std::uint8_t> b) override { binary[c].emplace_back(b.begin(), b.end()); }
  std::map<ClientId, std::vector<json>> text;
  std::map<ClientId, std::vector<std::vector<std::uint8_t>>> binary;
};

TEST(Foxglove, OpenSendsServerInfoAndAdvertiseWithOmgidlSchema) {
  Outbox out;
  FoxgloveServer s(out, {});
  s.add_channel("vehicle/state", "antiswing::msg::VehicleState", "struct VehicleState {};");
  s.on_open(1);
  ASSERT_EQ(out.text[1].size(), 2u);
  EXPECT_EQ(out.text[1][0]["op"], "serverInfo");
  EXPECT_TRUE(out.text[1][0]["capabilities"].empty());  // client publish disabled
  const json& ch = out.text[1][1]["channels"][0];
  EXPECT_EQ(out.text[1][1]["op"], "advertise");
  EXPECT_EQ(ch["topic"], "vehicle/state");
  EXPECT_EQ(ch["encoding"], "cdr");
  EXPECT_EQ(ch["schemaEncoding"], "omgidl");
  EXPECT_EQ(ch["schemaName"], "antiswing::msg::VehicleState");
  // A channel added later is advertised to connected clients.
  s.add_channel("setpoint", "antiswing::msg::Setpoint", "struct Setpoint {};");
  EXPECT_EQ(out.text[1].back()["channels"][0]["id"], 2);
}

TEST(Foxglove, SubscribedClientsGetMessageDataFrames) {
  Outbox out;
  FoxgloveServer s(out, {});
  const auto ch = s.add_channel("t", "T", "struct T {};");
  s.on_open(1);
  s.on_open(2);
  s.on_text(1, R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1}]})");
  EXPECT_EQ(s.subscriber_count(ch), 1u);
  const std::vector<std::uint8_t> cdr{0, 1, 0, 0, 42};
  s.publish(ch, 0x0102030405060708ull, cdr);
  ASSERT_EQ(out.binary[1].size(), 1u);
  EXPECT_TRUE(out.binary[2].empty());
  const auto& f = out.binary[1][0];
  ASSERT_EQ(f.size(), 13u + cdr.size());
  EXPECT_EQ(f[0], 0x01);
  EXPECT_EQ(f[1], 7);  // subscription id, little endian
  EXPECT_EQ(f[5], 0x08);
  EXPECT_EQ(f[12], 0x01);
  EXPECT_EQ(f[17], 42);
  s.on_text(1, R"({"op":"unsubscribe","subscriptionIds":[7]})");
  s.publish(ch, 1, cdr);
  EXPECT_EQ(out.binary[1].size(), 1u);
}

TEST(Foxglove, MalformedMessagesGetAnErrorStatusAndTheServerGoesOn) {
  Outbox out;
  FoxgloveServer s(out, {});
  const auto ch = s.add_channel("t", "T", "struct T {};");
  s.on_open(1);
  s.on_open(2);
  for (const char* bad : {"not json", "[1,2]", R"({"op":5})", R"({"op":"subscribe"})",
                          R"({"op":"subscribe","subscriptions":[{"id":"x","channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})", R"({"op":"dance"})"}) {
    const auto before = out.text[1].size();
    s.on_text(1, bad);
    ASSERT_EQ(out.text[1].size(), before + 1) << bad;
    EXPECT_EQ(out.text[1].back()["op"], "status") << bad;
    EXPECT_EQ(out.text[1].back()["level"], 2) << bad;
  }
  s.on_binary(1, std::vector<std::uint8_t>{0x09});
  EXPECT_EQ(out.text[1].back()["op"], "status");
  EXPECT_EQ(s.counters().malformed, 8u);
  s.on_text(2, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  s.publish(ch, 1, std::vector<std::uint8_t>{0, 1, 0, 0});
  EXPECT_EQ(out.binary[2].size(), 1u);
}

TEST(Foxglove, ClientPublishOnlyOnAllowedTopicsWhenEnabled) {
  Outbox out;
  std::vector<std::pair<std::string, std::size_t>> got;
  FoxgloveServerOptions o;
  o.client_publish_topics = {"sim/command"};
  FoxgloveServer s(out, o, [&](const std::string& t, std::span<const std::uint8_t> b) -> std::optional<std::string> {
    got.emplace_back(t, b.size());
    return std::nullopt;
  });
  s.on_open(1);
  EXPECT_EQ(out.text[1][0]["capabilities"][0], "clientPublish");
  s.on_text(1, R"({"op":"advertise","channels":[{"id":1,"topic":"sim/command","encoding":"cdr","schemaName":"X"},
                                               {"id":2,"topic":"actuators/motors","encoding":"cdr","schemaName":"Y"}]})");
  EXPECT_EQ(out.text[1].back()["op"], "status");
  EXPECT_NE(out.text[1].back()["message"].get<std::string>().find("actuators/motors"), std::string::npos);
  s.on_binary(1, std::vector<std::uint8_t>{0x01, 1, 0, 0, 0, 0, 1, 0, 0});
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].first, "sim/command");
  EXPECT_EQ(got[0].second, 4u);
  s.on_binary(1, std::vector<std::uint8_t>{0x01, 2, 0, 0, 0, 0, 1, 0, 0});  // the refused channel
  EXPECT_EQ(got.size(), 1u);
  EXPECT_EQ(out.text[1].back()["op"], "status");
  EXPECT_EQ(s.counters().client_publishes, 1u);
  EXPECT_EQ(s.counters().refused_publishes, 2u);
}

TEST(Foxglove, ClientPublishDisabledRefusesEveryAdvertise) {
  Outbox out;
  FoxgloveServer s(out, {});
  s.on_open(1);
  s.on_text(1, R"({"op":"advertise","channels":[{"id":1,"topic":"sim/command","encoding":"cdr","schemaName":"X"}]})");
  EXPECT_EQ(out.text[1].back()["level"], 2);
  EXPECT_NE(out.text[1].back()["message"].get<std::string>().find("disabled"), std::string::npos);
}

}  // namespace
}  // namespace antiswing::recording
