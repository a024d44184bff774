// Unit tests of the topic tools' core (docs/tools.md): grouping of built-in topic endpoints,
// the RxO rules, the hz/delay statistics, sample formatting, vectors, safety descriptions.
#include "antiswing/topic/topic_core.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace antiswing::topic {
namespace {

constexpr EndpointQos kSensor{false, false, false, 1, 100'000'000};
constexpr EndpointQos kStatus{true, true, false, 1, 0};

TEST(TopicCore, DescribesQos) {
  EXPECT_EQ(describe_qos(kSensor), "BEST_EFFORT VOLATILE KEEP_LAST 1 deadline 100 ms");
  EXPECT_EQ(describe_qos(kStatus), "RELIABLE TRANSIENT_LOCAL KEEP_LAST 1 deadline inf");
  EXPECT_EQ(describe_qos({true, false, true, 5, 1'500'000}), "RELIABLE VOLATILE KEEP_ALL deadline 1.500 ms");
}

TEST(TopicCore, RequestOfferRules) {
  EXPECT_FALSE(incompatible_policy(kSensor, kSensor));
  constexpr EndpointQos kWeak{false, false, false, 1, 0};
  EXPECT_FALSE(incompatible_policy(kStatus, kWeak)) << "a stronger offer satisfies a weaker request";
  EXPECT_FALSE(incompatible_policy(kSensor, kWeak)) << "a 100 ms deadline offer satisfies an infinite request";
  EndpointQos reliable = kSensor;
  reliable.reliable = true;
  EXPECT_EQ(incompatible_policy(kSensor, reliable), "RELIABILITY");
  EndpointQos durable = kSensor;
  durable.transient_local = true;
  EXPECT_EQ(incompatible_policy(kSensor, durable), "DURABILITY");
  EndpointQos tight = kSensor;
  tight.deadline_ns = 10'000'000;
  EXPECT_EQ(incompatible_policy(kSensor, tight), "DEADLINE") << "offered 100 ms cannot meet a 10 ms request";
  EXPECT_EQ(incompatible_policy(kStatus, tight), "DEADLINE") << "an infinite offer cannot meet a finite request";
  EXPECT_FALSE(incompatible_policy(tight, kSensor));
  EndpointQos deep = kSensor;
  deep.depth = 50;
  deep.keep_all = true;
  EXPECT_FALSE(incompatible_policy(kSensor, deep)) << "history never prevents a match";
}

TEST(TopicCore, GroupsEndpointsPerTopic) {
  EndpointQos reliable = kSensor;
  reliable.reliable = true;
  const std::vector<Endpoint> eps{
      {"vehicle/state", "antiswing::msg::VehicleState", "p1", true, kSensor},
      {"vehicle/state", "antiswing::msg::VehicleState", "p2", false, kSensor},
      {"vehicle/state", "antiswing::msg::VehicleState", "p3", false, kSensor},
      {"vehicle/state", "antiswing::msg::VehicleState", "p4", false, reliable},
      {"safety/status", "antiswing::msg::SafetyStatus", "p1", true, kStatus},
  };
  const auto topics = group_topics(eps);
  ASSERT_EQ(topics.size(), 2U);
  EXPECT_EQ(topics[0].name, "safety/status");  // sorted by name
  EXPECT_EQ(topics[0].publishers, 1);
  EXPECT_EQ(topics[0].subscribers, 0);
  EXPECT_TRUE(topics[0].incompatible.empty());
  const TopicEntry& vs = topics[1];
  EXPECT_EQ(vs.publishers, 1);
  EXPECT_EQ(vs.subscribers, 3);
  EXPECT_EQ(vs.writer_qos.size(), 1U);
  EXPECT_EQ(vs.reader_qos.size(), 2U) << "distinct reader QoS";
  ASSERT_EQ(vs.incompatible.size(), 1U);
  EXPECT_NE(vs.incompatible[0].find("RELIABILITY"), std::string::npos);
  const std::string text = format_topic_list(topics);
  EXPECT_NE(text.find("vehicle/state  antiswing::msg::VehicleState  publishers 1  subscribers 3"), std::string::npos)
      << text;
  EXPECT_NE(text.find("writer QoS: BEST_EFFORT VOLATILE KEEP_LAST 1 deadline 100 ms"), std::string::npos) << text;
  EXPECT_NE(text.find("INCOMPATIBLE: reader [RELIABLE"), std::string::npos) << text;
  const auto j = topic_list_json(topics);
  ASSERT_EQ(j.size(), 2U);
  EXPECT_EQ(j[1]["subscribers"], 3);
  EXPECT_EQ(j[1]["writer_qos"][0]["reliability"], "BEST_EFFORT");
  EXPECT_EQ(j[1]["writer_qos"][0]["deadline_ns"], 100'000'000);
}

TEST(TopicCore, FlagsATypeConflict) {
  const auto topics = group_topics({{"x", "A", "p1", true, kSensor}, {"x", "B", "p2", false, kSensor}});
  ASSERT_EQ(topics.size(), 1U);
  EXPECT_EQ(topics[0].types.size(), 2U);
  EXPECT_NE(format_topic_list(topics).find("TYPE CONFLICT"), std::string::npos);
}

TEST(TopicCore, RateOfRegularArrivals) {
  RateMeter m(10);
  EXPECT_EQ(m.rate_hz(), 0.0);
  for (int i = 0; i <= 20; ++i) m.on_sample(1'000'000'000LL + i * 20'000'000LL);  // 50 Hz
  EXPECT_NEAR(m.rate_hz(), 50.0, 1e-9);
  const WindowSummary p = m.periods();
  EXPECT_EQ(p.count, 10U) << "the window keeps the last 10 periods";
  EXPECT_NEAR(p.min, 0.02, 1e-12);
  EXPECT_NEAR(p.max, 0.02, 1e-12);
  EXPECT_NEAR(p.stddev, 0.0, 1e-12);
  EXPECT_EQ(m.samples(), 21U);
  EXPECT_EQ(m.line().rfind("rate 50.00 Hz  period mean 20.00 ms", 0), 0U) << m.line();
}

TEST(TopicCore, RateStatisticsOfIrregularArrivals) {
  RateMeter m(100);
  // periods 10 ms and 30 ms alternating: mean 20 ms, std 10 ms, min 10, max 30.
  std::int64_t t = 0;
  m.on_sample(t);
  for (int i = 0; i < 10; ++i) {
    t += (i % 2 == 0) ? 10'000'000 : 30'000'000;
    m.on_sample(t);
  }
  m.on_sample(t);  // a duplicate arrival time is ignored
  const WindowSummary p = m.periods();
  EXPECT_EQ(p.count, 10U);
  EXPECT_NEAR(p.mean, 0.02, 1e-12);
  EXPECT_NEAR(p.stddev, 0.01, 1e-12);
  EXPECT_NEAR(p.min, 0.01, 1e-12);
  EXPECT_NEAR(p.max, 0.03, 1e-12);
  EXPECT_NEAR(m.rate_hz(), 50.0, 1e-9);
}

TEST(TopicCore, DelayFromTimestampSample) {
  DelayMeter d(3);
  d.on_sample(1'020'000'000, 1'000'000'000);  // 20 ms
  d.on_sample(2'030'000'000, 2'000'000'000);  // 30 ms
  d.on_sample(3'040'000'000, 3'000'000'000);  // 40 ms
  d.on_sample(4'050'000'000, 4'000'000'000);  // 50 ms: the 20 ms one leaves the window
  const WindowSummary a = d.ages();
  EXPECT_EQ(a.count, 3U);
  EXPECT_NEAR(a.mean, 0.04, 1e-9);
  EXPECT_NEAR(a.min, 0.03, 1e-9);
  EXPECT_NEAR(a.max, 0.05, 1e-9);
  EXPECT_EQ(d.line().rfind("delay mean 40.00 ms  min 30.00 ms  max 50.00 ms", 0), 0U) << d.line();
  d.on_sample(5'000'000'000, 5'010'000'000);  // stamped in the future: a negative age, kept
  EXPECT_NEAR(d.ages().min, -0.01, 1e-9);
}

const char* const kIdl = R"(module m {
@final
struct Inner { double p[3]; unsigned long long stamp; };
@final
struct S {
  unsigned long long timestamp_sample;
  long long signed_big;
  octet state;
  boolean ok;
  double q[2];
  float f;
  char name[8];
  Inner inner;
  long grid[2][2];
};
};
)";

std::vector<std::uint8_t> encode_sample() {
  // XCDR1 little endian: header 00 01 00 00, then the fields with natural alignment.
  std::vector<std::uint8_t> b{0x00, 0x01, 0x00, 0x00};
  auto align = [&](std::size_t a) {
    while ((b.size() - 4) % a) b.push_back(0);
  };
  auto put = [&](const void* p, std::size_t n) {
    align(n);
    const auto* c = static_cast<const std::uint8_t*>(p);
    b.insert(b.end(), c, c + n);
  };
  const std::uint64_t ts = 9'007'199'254'740'993ULL;  // 2^53 + 1: not exact as a double
  put(&ts, 8);
  const std::int64_t big = -5;
  put(&big, 8);
  const std::uint8_t state = 2, ok = 1;
  put(&state, 1);
  put(&ok, 1);
  const double q[2] = {1.0, -2.5};
  put(&q[0], 8);
  put(&q[1], 8);
  const float f = 0.5F;
  put(&f, 4);
  const char name[8] = "quad";
  for (const char c : name) b.push_back(static_cast<std::uint8_t>(c));
  const double p[3] = {0.25, 0.5, 0.75};
  for (const double x : p) put(&x, 8);
  const std::uint64_t stamp = 7;
  put(&stamp, 8);
  const std::int32_t grid[4] = {1, 2, 3, -4};
  for (const auto g : grid) put(&g, 4);
  return b;
}

TEST(TopicCore, SampleToJsonKeepsTypesAndShape) {
  const auto schema = recording::IdlSchema::parse(kIdl);
  const auto bytes = encode_sample();
  const auto sample = recording::decode_cdr(schema, "m::S", bytes);
  const nlohmann::ordered_json j = sample_to_json(sample, schema, "m::S");
  EXPECT_EQ(j["timestamp_sample"].get<std::uint64_t>(), 9'007'199'254'740'993ULL) << "64-bit exact";
  EXPECT_EQ(j["signed_big"].get<std::int64_t>(), -5);
  EXPECT_EQ(j["state"], 2);
  EXPECT_EQ(j["ok"], true);
  ASSERT_TRUE(j["q"].is_array());
  EXPECT_TRUE(j["q"][0].is_number_float()) << "a double that happens to be whole stays a float";
  EXPECT_EQ(j["q"][1].get<double>(), -2.5);
  EXPECT_EQ(j["f"].get<double>(), 0.5);
  EXPECT_EQ(j["name"], "quad");
  EXPECT_EQ(j["inner"]["p"][2].get<double>(), 0.75);
  EXPECT_EQ(j["inner"]["stamp"], 7);
  EXPECT_EQ(j["grid"][1][1], -4);
  const std::string y = to_yaml(j);
  EXPECT_NE(y.find("timestamp_sample: 9007199254740993\n"), std::string::npos) << y;
  EXPECT_NE(y.find("q: [1, -2.5]\n"), std::string::npos) << y;
  EXPECT_NE(y.find("name: \"quad\"\n"), std::string::npos) << y;
  EXPECT_NE(y.find("inner:\n  p: [0.25, 0.5, 0.75]\n  stamp: 7\n"), std::string::npos) << y;
  EXPECT_NE(y.find("grid:\n  - [1, 2]\n  - [3, -4]\n"), std::string::npos) << y;
}

TEST(TopicCore, ParsesVectors) {
  const std::array<double, 3> v{1.0, -2.0, 0.5};
  EXPECT_EQ(parse_vector3("1,-2,0.5"), v);
  EXPECT_EQ(parse_vector3("1 -2 0.5"), v);
  EXPECT_EQ(parse_vector3(" [1, -2, 0.5] "), v);
  EXPECT_EQ(parse_vector3("1e0,-2e0,5e-1"), v);
  for (const char* bad :
       {"", "1,2", "1,2,3,4", "a,b,c", "1,2,x", "nan,0,0", "inf,0,0", "[1,2,3", "1,,2,3", "1,2,3]", "1.2.3,0,0"}) {
    EXPECT_FALSE(parse_vector3(bad)) << bad;
  }
}

TEST(TopicCore, NamesStatesAndRules) {
  EXPECT_EQ(safety_state_name(0), "NOMINAL");
  EXPECT_EQ(safety_state_name(3), "KILL");
  EXPECT_EQ(safety_state_name(9), "UNKNOWN(9)");
  EXPECT_EQ(mixer_state_name(1), "ARMED");
  EXPECT_EQ(mixer_state_name(3), "KILLED");
  EXPECT_EQ(rule_names(0), "none");
  EXPECT_EQ(rule_names((1U << 3) | (1U << 5)), "SWING_ANGLE,STALE_DATA");
}

TEST(TopicCore, DescribesSafety) {
  SafetyView s;
  EXPECT_EQ(describe_safety(s), "NOMINAL; violated none; cause none; transitions 0, non-finite samples 0");
  s.state = 1;
  s.previous_state = 0;
  s.transitions = 3;
  s.violated_rules = 1U << 3;
  s.cause_rules = 1U << 3;
  s.worst_rule = 3;
  s.worst_value = 0.2;   // rad
  s.worst_limit = 0.17;  // rad
  s.reason = "swing 11.5 deg";
  const std::string d = describe_safety(s);
  EXPECT_EQ(d,
            "WARNING (was NOMINAL): SWING_ANGLE 11.5 deg (limit 9.74 deg); violated SWING_ANGLE; cause SWING_ANGLE; "
            "reason \"swing 11.5 deg\"; transitions 3, non-finite samples 0");
  s.worst_rule = 5;
  s.worst_value = 0.25;
  s.worst_limit = 0.1;
  EXPECT_NE(describe_safety(s).find("STALE_DATA 0.25 s (limit 0.1 s)"), std::string::npos);
}

}  // namespace
}  // namespace antiswing::topic
