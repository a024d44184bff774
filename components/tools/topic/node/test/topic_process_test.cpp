// Integration: antiswing-topic (Cyclone DDS) observing a Fast DDS peer (topic_test_peer.cpp)
// on loopback: list, echo, hz, delay, a QoS mismatch named, safety, arming with the mixer's
// answer, sim commands, bad input. Each test runs in its own network namespace (ctest).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <regex>
#include <sstream>

#include "process_fixture.hpp"

namespace {

using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;

constexpr const char* kDomain = "191";

class TopicTool : public antiswing::testing::ProcessFixture {
 protected:
  /// Starts the Fast DDS peer and waits for its endpoints.
  void start_peer(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{PEER_BIN, "--domain", kDomain, "--log-level", "warn"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    peer_ = std::make_unique<ChildProcess>(argv);
    ASSERT_TRUE(peer_->wait_for_stdout("ready", 20s)) << peer_->stderr_text();
  }
  /// Runs antiswing-topic with `args` to its end; returns the exit code.
  static int run(ChildProcess& p) {
    const auto rc = p.wait_for_exit(60s);
    return rc ? *rc : -1;
  }
  static ChildProcess tool(std::vector<std::string> args) {
    std::vector<std::string> argv{TOPIC_BIN};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--domain", kDomain});
    return ChildProcess(argv);
  }
  static double number_after(const std::string& text, const std::string& label) {
    const std::regex re(label + " ([-0-9.]+)");
    std::smatch m;
    std::string last;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
      last = (*it)[1];
    return last.empty() ? -1e9 : std::stod(last);
  }
  std::unique_ptr<ChildProcess> peer_;
};

TEST_F(TopicTool, ListShowsTopicsWithQosAndEndpointCounts) {
  start_peer();
  auto p = tool({"list", "--wait", "3"});
  ASSERT_EQ(run(p), 0) << p.stderr_text();
  const std::string& o = p.stdout_text();
  EXPECT_NE(o.find("vehicle/state  antiswing::msg::VehicleState  publishers 1  subscribers 0"), std::string::npos) << o;
  EXPECT_NE(o.find("writer QoS: BEST_EFFORT VOLATILE"), std::string::npos) << o;
  EXPECT_NE(o.find("deadline 100 ms"), std::string::npos) << o;
  EXPECT_NE(o.find("command/arming  antiswing::msg::ArmingCommand  publishers 0  subscribers 1"), std::string::npos)
      << o;
  EXPECT_NE(o.find("safety/status  antiswing::msg::SafetyStatus  publishers 1  subscribers 0"), std::string::npos) << o;
  EXPECT_NE(o.find("writer QoS: RELIABLE TRANSIENT_LOCAL"), std::string::npos) << o;
  auto j = tool({"list", "--wait", "3", "--format", "json"});
  ASSERT_EQ(run(j), 0) << j.stderr_text();
  const auto arr = nlohmann::json::parse(j.stdout_text());
  bool seen = false;
  for (const auto& t : arr) {
    if (t["topic"] != "vehicle/state") continue;
    seen = true;
    EXPECT_EQ(t["publishers"], 1);
    EXPECT_EQ(t["writer_qos"][0]["reliability"], "BEST_EFFORT");
    EXPECT_EQ(t["writer_qos"][0]["deadline_ns"], 100'000'000);
  }
  EXPECT_TRUE(seen) << j.stdout_text();
}

TEST_F(TopicTool, EchoPrintsThePublishedValues) {
  start_peer();
  auto p = tool({"echo", "vehicle/state", "--count", "3", "--format", "json"});
  ASSERT_EQ(run(p), 0) << p.stderr_text();
  std::istringstream lines(p.stdout_text());
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    ASSERT_EQ(j["q"].size(), 8U);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(j["q"][static_cast<std::size_t>(i)].get<double>(), i + 0.5);
    EXPECT_EQ(j["valid"], true);
    EXPECT_GT(j["timestamp_sample"].get<std::uint64_t>(), 0U);
    ++n;
  }
  EXPECT_EQ(n, 3) << "--count 3 prints three samples, then exits";
  auto y = tool({"echo", "vehicle/state", "--count", "1"});
  ASSERT_EQ(run(y), 0) << y.stderr_text();
  EXPECT_NE(y.stdout_text().find("---\ntimestamp_sample: "), std::string::npos) << y.stdout_text();
  EXPECT_NE(y.stdout_text().find("q: [0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5]"), std::string::npos) << y.stdout_text();
}

TEST_F(TopicTool, HzMeasuresThePublishRate) {
  start_peer({"--rate", "50"});
  auto p = tool({"hz", "vehicle/state", "--duration", "3"});
  ASSERT_EQ(run(p), 0) << p.stderr_text();
  const double rate = number_after(p.stdout_text(), "rate");
  // 50 Hz published; the band is generous because the machine is shared and loaded.
  EXPECT_GT(rate, 35.0) << p.stdout_text();
  EXPECT_LT(rate, 65.0) << p.stdout_text();
  EXPECT_NE(p.stdout_text().find("(final)"), std::string::npos);
  const double min_ms = number_after(p.stdout_text(), "min"), max_ms = number_after(p.stdout_text(), "max");
  // A period can be ~0: after a stall of the loaded machine two samples arrive in one burst.
  EXPECT_GE(min_ms, 0.0) << p.stdout_text();
  EXPECT_GE(max_ms, min_ms) << p.stdout_text();
  const double mean_ms = number_after(p.stdout_text(), "period mean");
  EXPECT_NEAR(1000.0 / mean_ms, rate, 1e-6 * rate + 0.05) << "rate = 1 / mean period";
  EXPECT_GT(number_after(p.stdout_text(), "window"), 50.0) << "3 s at 50 Hz fill most of the window";
}

TEST_F(TopicTool, DelayIsTheAgeOfTimestampSample) {
  start_peer({"--age-ms", "40"});
  auto p = tool({"delay", "vehicle/state", "--duration", "2"});
  ASSERT_EQ(run(p), 0) << p.stderr_text();
  const double mean = number_after(p.stdout_text(), "delay mean");
  EXPECT_GE(mean, 40.0) << "stamped 40 ms before publishing: " << p.stdout_text();
  EXPECT_LT(mean, 40.0 + 250.0) << "loopback delivery adds little: " << p.stdout_text();
}

TEST_F(TopicTool, QosMismatchIsReportedByPolicyName) {
  start_peer();
  // The writer offers BEST_EFFORT: a RELIABLE request cannot match.
  auto p = tool({"echo", "vehicle/state", "--reliability", "reliable", "--timeout", "3"});
  EXPECT_EQ(run(p), 1);
  EXPECT_NE(p.stderr_text().find("policy RELIABILITY"), std::string::npos) << p.stderr_text();
  EXPECT_EQ(p.stdout_text(), "") << "no sample printed";
  // The writer offers a 100 ms deadline: a 10 ms request cannot match.
  auto d = tool({"hz", "vehicle/state", "--deadline", "0.01", "--timeout", "3"});
  EXPECT_EQ(run(d), 1);
  EXPECT_NE(d.stderr_text().find("policy DEADLINE"), std::string::npos) << d.stderr_text();
}

TEST_F(TopicTool, SafetyPrintsStateAndReasons) {
  start_peer();
  auto p = tool({"safety", "--once"});
  ASSERT_EQ(run(p), 0) << p.stderr_text();
  EXPECT_NE(p.stdout_text().find("safety: WARNING (was NOMINAL): SWING_ANGLE 11.5 deg (limit 9.74 deg)"),
            std::string::npos)
      << p.stdout_text();
  EXPECT_NE(p.stdout_text().find("reason \"test peer: swing angle\""), std::string::npos) << p.stdout_text();
}

TEST_F(TopicTool, ArmAndDisarmReachTheMixerAndPrintItsAnswer) {
  start_peer();
  auto a = tool({"arm", "--answer-timeout", "10"});
  ASSERT_EQ(run(a), 0) << a.stdout_text() << a.stderr_text();
  EXPECT_NE(a.stdout_text().find("sent ARM_ARM"), std::string::npos) << a.stdout_text();
  EXPECT_NE(a.stdout_text().find("mixer: ARMED (was DISARMED)"), std::string::npos) << a.stdout_text();
  EXPECT_TRUE(peer_->wait_for_stdout("arming kind 0", 5s)) << peer_->stdout_text();
  EXPECT_NE(peer_->stdout_text().find("source 'antiswing arm'"), std::string::npos);
  auto d = tool({"disarm", "--answer-timeout", "10"});
  ASSERT_EQ(run(d), 0) << d.stdout_text() << d.stderr_text();
  EXPECT_NE(d.stdout_text().find("mixer: DISARMED (was ARMED)"), std::string::npos) << d.stdout_text();
  EXPECT_TRUE(peer_->wait_for_stdout("arming kind 1", 5s));
  auto k = tool({"kill", "--answer-timeout", "10"});
  ASSERT_EQ(run(k), 0) << k.stdout_text() << k.stderr_text();
  EXPECT_NE(k.stdout_text().find("mixer: KILLED"), std::string::npos) << k.stdout_text();
}

TEST_F(TopicTool, ARefusedArmExitsThreeWithTheReason) {
  start_peer({"--refuse-arm"});
  auto a = tool({"arm", "--answer-timeout", "10"});
  EXPECT_EQ(run(a), 3) << a.stdout_text() << a.stderr_text();
  EXPECT_NE(a.stdout_text().find("mixer refused: ARM refused: safety state WARNING (state DISARMED)"),
            std::string::npos)
      << a.stdout_text();
}

TEST_F(TopicTool, ArmWithoutAMixerExitsOne) {
  auto a = tool({"arm", "--answer-timeout", "1"});
  EXPECT_EQ(run(a), 1);
  EXPECT_NE(a.stderr_text().find("no mixer"), std::string::npos) << a.stderr_text();
}

TEST_F(TopicTool, SimCommandsReachTheSimulator) {
  start_peer();
  auto p = tool({"push", "2,-1,0", "--duration", "0.25"});
  ASSERT_EQ(run(p), 0) << p.stderr_text();
  EXPECT_NE(p.stdout_text().find("sent SIM_PUSH force_W [2, -1, 0] N for 0.25 s"), std::string::npos)
      << p.stdout_text();
  EXPECT_TRUE(peer_->wait_for_stdout("sim kind 0 force 2 -1 0 wind 0 0 0 duration 0.25", 5s)) << peer_->stdout_text();
  auto w = tool({"wind", "[1.5, 0, 0]"});
  ASSERT_EQ(run(w), 0) << w.stderr_text();
  EXPECT_TRUE(peer_->wait_for_stdout("sim kind 1 force 0 0 0 wind 1.5 0 0", 5s)) << peer_->stdout_text();
  auto u = tool({"unclasp"});
  ASSERT_EQ(run(u), 0) << u.stderr_text();
  EXPECT_TRUE(peer_->wait_for_stdout("sim kind 3", 5s)) << peer_->stdout_text();
}

TEST_F(TopicTool, TheAntiswingToolDispatchesToIt) {
  start_peer();
  ChildProcess p({TOOL_BIN, "topic", "echo", "vehicle/state", "--count", "1", "--format", "json", "--domain", kDomain});
  ASSERT_EQ(run(p), 0) << p.stderr_text();
  EXPECT_EQ(nlohmann::json::parse(p.stdout_text())["q"][7].get<double>(), 7.5);
  ChildProcess s({TOOL_BIN, "safety", "--once", "--domain", kDomain});
  ASSERT_EQ(run(s), 0) << s.stderr_text();
  EXPECT_NE(s.stdout_text().find("safety: WARNING"), std::string::npos);
}

TEST_F(TopicTool, BadInputIsOneLineAndExitTwo) {
  expect_bad_input(TOPIC_BIN, {"echo", "no/such/topic", "--wait", "0.3", "--domain", kDomain},
                   {"unknown topic 'no/such/topic'"});
  expect_bad_input(TOPIC_BIN, {"push", "1,x,2", "--domain", kDomain}, {"push", "'1,x,2'", "three finite numbers"});
  expect_bad_input(TOPIC_BIN, {"wind", "1,2", "--domain", kDomain}, {"wind", "'1,2'"});
  expect_bad_input(TOPIC_BIN, {"echo", "vehicle/state", "--format", "xml"}, {"--format"});
  expect_bad_input(TOPIC_BIN, {"frobnicate"}, {"subcommand"});
}

}  // namespace
