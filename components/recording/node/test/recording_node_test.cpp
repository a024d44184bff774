#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <regex>

#include "antiswing/config/yaml_loader.hpp"

#include "antiswing/recording/cyclone_cdr.hpp"
#include "antiswing/recording/recording_node.hpp"

namespace antiswing::recording {
namespace {

std::vector<std::uint8_t> state_cdr(std::uint64_t ts) {
  std::vector<std::uint8_t> b{0x00, 0x01, 0x00, 0x00};
  auto u64 = [&](std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  u64(ts);
  u64(ts + 1);
  for (int i = 0; i < 16; ++i) u64(0);  // q, qd = 0.0
  b.push_back(1);
  b.push_back(1);
  b.push_back(1);
  while ((b.size() - 4) % 8 != 0) b.push_back(0);  // q_std, qd_std: 8-aligned after the flags
  for (int i = 0; i < 16; ++i) u64(0);
  return b;
}

IdlCatalog catalog() { return IdlCatalog(std::string(ANTISWING_SOURCE_DIR) + "/idl"); }

TEST(Topics, EveryTopicOfTheGraphHasIdlAndACycloneType) {
  auto idl = catalog();
  for (const auto& t : bus::topic_info::kAll) {
    EXPECT_NE(cyclone_descriptor_for(t), nullptr) << t.name;
    EXPECT_NO_THROW(idl.idl_for(std::string(t.type_name))) << t.name;
  }
}

TEST(RecorderNode, ChannelsWithIdlSchemasAndTimesFromStepAndSample) {
  QueueCdrSource src({bus::topic_info::kVehicleState, bus::topic_info::kSetpoint});
  auto idl = catalog();
  VectorSink sink;
  McapWriter w(sink, {});
  RecordingConfig cfg;
  cfg.chunk_period_s = 0.1;
  RecorderNode node(src, w, idl, cfg);
  src.push(0, state_cdr(777));
  node.step(1'000'000'000);
  src.push(0, state_cdr(888));
  src.push(0, {0x00, 0x01, 0x00, 0x00, 0x05});  // too short: recorded, counted undecodable
  node.step(1'050'000'000);
  EXPECT_EQ(w.chunk_count(), 0u);
  node.step(1'100'000'000);  // chunk period reached
  EXPECT_EQ(w.chunk_count(), 1u);
  node.finish(1'200'000'000);
  const McapContents c = read_mcap(sink.data);
  ASSERT_TRUE(c.has_summary);
  ASSERT_EQ(c.messages.size(), 3u);
  EXPECT_EQ(c.messages[0].log_time, 1'000'000'000u);
  EXPECT_EQ(c.messages[0].publish_time, 777u);
  EXPECT_EQ(c.messages[1].publish_time, 888u);
  EXPECT_EQ(c.messages[1].sequence, 1u);
  EXPECT_EQ(c.messages[2].publish_time, 1'050'000'000u);  // undecodable: log time
  EXPECT_EQ(node.counters()[0].undecodable, 1u);
  EXPECT_EQ(c.messages[0].data, state_cdr(777));  // the bytes as received
  const auto& ch = c.channels.at(c.messages[0].channel_id);
  EXPECT_EQ(ch.topic, "vehicle/state");
  EXPECT_EQ(ch.message_encoding, "cdr");
  const auto& s = c.schemas.at(ch.schema_id);
  EXPECT_EQ(s.name, "antiswing::msg::VehicleState");
  EXPECT_EQ(s.encoding, "omgidl");
  EXPECT_EQ(s.data, idl.idl_for("antiswing::msg::VehicleState"));
  EXPECT_EQ(c.channels.size(), 2u);  // setpoint too, with no messages
}

struct Outbox final : FoxgloveOutbox {
  void send_text(ClientId c, const std::string& t) override { text[c].push_back(nlohmann::json::parse(t)); }
  void send_binary(ClientId c, std::span<const std::uint8_t> b) override { binary[c].emplace_back(b.begin(), b.end()); }
  std::map<ClientId, std::vector<nlohmann::json>> text;
  std::map<ClientId, std::vector<std::vector<std::uint8_t>>> binary;
};

struct Sink final : CdrSink {
  std::optional<std::string> write(const std::string& topic, std::span<const std::uint8_t> cdr) override {
    got.emplace_back(topic, std::vector<std::uint8_t>(cdr.begin(), cdr.end()));
    return std::nullopt;
  }
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> got;
};

TEST(LiveViewNode, StreamsSamplesToSubscribersAndForwardsAllowedPublishes) {
  QueueCdrSource src({bus::topic_info::kVehicleState});
  auto idl = catalog();
  Outbox out;
  Sink sink;
  RecordingConfig cfg;
  cfg.view_client_publish = true;
  LiveViewNode node(src, out, idl, cfg, &sink);
  node.server().on_open(1);
  EXPECT_EQ(out.text[1][1]["channels"][0]["schema"], idl.idl_for("antiswing::msg::VehicleState"));
  node.server().on_text(1, R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":1}]})");
  src.push(0, state_cdr(5));
  node.step(42);
  ASSERT_EQ(out.binary[1].size(), 1u);
  EXPECT_EQ(out.binary[1][0][5], 42);  // timestamp = step time
  EXPECT_EQ(std::vector<std::uint8_t>(out.binary[1][0].begin() + 13, out.binary[1][0].end()), state_cdr(5));
  node.server().on_text(
      1, R"({"op":"advertise","channels":[{"id":9,"topic":"sim/command","encoding":"cdr","schemaName":"S"}]})");
  node.server().on_binary(1, std::vector<std::uint8_t>{0x01, 9, 0, 0, 0, 0, 1, 0, 0});
  ASSERT_EQ(sink.got.size(), 1u);
  EXPECT_EQ(sink.got[0].first, "sim/command");
}

TEST(LiveViewNode, ClientPublishOffByDefault) {
  QueueCdrSource src({bus::topic_info::kVehicleState});
  auto idl = catalog();
  Outbox out;
  Sink sink;
  LiveViewNode node(src, out, idl, RecordingConfig{}, &sink);
  node.server().on_open(1);
  node.server().on_text(
      1, R"({"op":"advertise","channels":[{"id":9,"topic":"sim/command","encoding":"cdr","schemaName":"S"}]})");
  node.server().on_binary(1, std::vector<std::uint8_t>{0x01, 9, 0, 0, 0, 0, 1, 0, 0});
  EXPECT_TRUE(sink.got.empty());
  EXPECT_EQ(out.text[1].back()["op"], "status");
}

TEST(FormatInfo, ChannelsCountsRatesDurationAndTruncation) {
  VectorSink sink;
  McapWriter w(sink, {});
  const auto ch = w.add_channel(w.add_schema("antiswing::msg::X", "omgidl", "struct X { double a; };"), "x/y", "cdr");
  for (int i = 0; i <= 100; ++i)
    w.write_message(ch, 0, 1'000'000'000ull + 10'000'000ull * static_cast<std::uint64_t>(i), 0,
                    std::vector<std::uint8_t>(12));
  w.flush_chunk();
  auto c = read_mcap(sink.data);
  const std::string s = format_info("f.mcap", sink.data.size(), c);
  EXPECT_NE(s.find("messages:    101"), std::string::npos) << s;
  EXPECT_NE(s.find("duration:    1.000 s"), std::string::npos) << s;
  EXPECT_NE(s.find("101 msgs (101.00 Hz)"), std::string::npos) << s;
  EXPECT_NE(s.find("antiswing::msg::X [omgidl] [cdr]"), std::string::npos) << s;
  EXPECT_NE(s.find("WARNING: truncated"), std::string::npos) << s;
}

TEST(Config, ShippedFileLoadsAndEqualsTheDefaults) {
  const auto c = config::load_file<RecordingConfig>(std::string(ANTISWING_SOURCE_DIR) + "/config/recording.yaml");
  const RecordingConfig d;
  EXPECT_EQ(c.rate_hz, d.rate_hz);
  EXPECT_EQ(c.chunk_period_s, d.chunk_period_s);
  EXPECT_EQ(c.compression, d.compression);
  EXPECT_EQ(c.view_port, d.view_port);
  EXPECT_EQ(c.view_client_publish, d.view_client_publish);
}

TEST(FoxgloveLayout, ThreeThesisPlotsSafetyAnd3dOnTopicsOfTheGraph) {
  std::ifstream in(std::string(ANTISWING_SOURCE_DIR) + "/deploy/foxglove/antiswing_layout.json");
  const auto j = nlohmann::json::parse(in);
  int plots = 0, safety = 0, three_d = 0;
  for (const auto& [id, cfg] : j.at("configById").items()) {
    if (id.rfind("Plot!", 0) == 0) {
      ++plots;
      for (const auto& p : cfg.at("paths"))
        EXPECT_EQ(p.at("value").get<std::string>().rfind("/antiswing/errors.", 0), 0u);
    }
    if (id.rfind("StateTransitions!", 0) == 0) {
      ++safety;
      EXPECT_EQ(cfg.at("paths")[0].at("value"), "\"safety/status\".state");
    }
    if (id.rfind("3D!", 0) == 0) {
      ++three_d;
      EXPECT_TRUE(cfg.at("topics").contains("/antiswing/scene"));
    }
  }
  EXPECT_EQ(plots, 3);
  EXPECT_EQ(safety, 1);
  EXPECT_EQ(three_d, 1);
  // The user scripts read topics of the graph and produce what the panels show.
  std::string outputs;
  for (const auto& [id, node] : j.at("userNodes").items()) {
    const std::string src = node.at("sourceCode");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(src, m, std::regex(R"re(inputs = \[([^\]]*)\])re"))) << id;
    const std::string list = m[1];
    const std::regex quoted(R"re("([^"]+)")re");
    for (std::sregex_iterator it(list.begin(), list.end(), quoted), end; it != end; ++it) {
      EXPECT_NE(bus::find_topic((*it)[1].str()), nullptr) << (*it)[1].str();
    }
    ASSERT_TRUE(std::regex_search(src, m, std::regex(R"re(output = "([^"]+)")re"))) << id;
    outputs += m[1].str() + " ";
  }
  EXPECT_NE(outputs.find("/antiswing/errors"), std::string::npos);
  EXPECT_NE(outputs.find("/antiswing/scene"), std::string::npos);
}

}  // namespace
}  // namespace antiswing::recording
