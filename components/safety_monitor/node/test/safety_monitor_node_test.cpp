// Functional tests of SafetyMonitorNode driven through its ports without DDS: the inputs a
// Cyclone adapter would deliver are filled directly; the decisions and heartbeats it
// publishes are recorded. Also: the shipped config/safety_monitor.yaml loads and is the
// schema's defaults.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

#include "antiswing/config/doc_writer.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/safety_monitor/safety_monitor_node.hpp"

namespace antiswing::safety_monitor {
namespace {

using safety::SafetyState;
using safety::WatchedTopic;
constexpr std::int64_t kMs = 1'000'000;

/// Ports of a test: `next` is handed over at the next read(); publications are recorded. With
/// `clock` set, a read() takes `read_takes_ns` of that clock (a tick preempted before its read).
class FakePorts final : public MonitorPorts {
 public:
  void read(MonitorInputs& in) override {
    if (clock != nullptr) clock->advance(read_takes_ns);
    in = next;
    next.clear();
  }
  runtime::ManualClock* clock = nullptr;
  std::int64_t read_takes_ns = 0;
  void publish(std::int64_t t_ns, const safety::Decision& d) override { published.push_back({t_ns, d}); }
  void heartbeat(const MonitorHeartbeat& hb, bool last) override {
    beats.push_back(hb);
    if (last) ++final_beats;
  }
  MonitorInputs next;
  std::vector<std::pair<std::int64_t, safety::Decision>> published;
  std::vector<MonitorHeartbeat> beats;
  int final_beats = 0;
};

SafetyMonitorConfig quiet() {
  SafetyMonitorConfig c;
  c.rules.startup_grace_s = 0.0;
  c.rules.min_dwell_s = 0.0;
  c.rules.latch_kill = false;
  auto& s = c.rules.stale_data;
  s.mocap_pose_s = s.swing_s = s.control_wrench_s = 0.0;
  s.vehicle_state_s = 0.1;
  c.rules.liveness.components = {{"controller", 1.0}};
  return c;
}

safety::StateSample hover(std::int64_t t) {
  safety::StateSample s;
  s.timestamp_sample = static_cast<std::uint64_t>(t);
  s.q[2] = 1.0;
  return s;
}

safety::HeartbeatSample beat(std::int64_t t) {
  safety::HeartbeatSample b;
  b.timestamp_sample = static_cast<std::uint64_t>(t);
  b.name = "controller";
  return b;
}

TEST(SafetyMonitorNode, ShippedConfigLoadsAndEqualsTheDefaults) {
  auto cfg = config::load_file<SafetyMonitorConfig>(ANTISWING_SOURCE_DIR "/config/safety_monitor.yaml");
  safety::check(cfg.rules, "config/safety_monitor.yaml");
  // Same key table with the file's values as defaults: the file states every default.
  SafetyMonitorConfig defaults;
  std::ostringstream a;
  std::ostringstream b;
  config::write_markdown(a, [&cfg](config::Visitor& v) { visit_config(v, cfg); });
  config::write_markdown(b, [&defaults](config::Visitor& v) { visit_config(v, defaults); });
  EXPECT_EQ(cfg.rules.liveness.components.size(), defaults.rules.liveness.components.size());
  EXPECT_EQ(a.str(), b.str());
}

TEST(SafetyMonitorNode, PublishesPeriodicallyAndAtOnceOnATransition) {
  FakePorts ports;
  auto cfg = quiet();
  cfg.publish_period_s = 0.1;
  SafetyMonitorNode node(ports, cfg);
  std::int64_t t = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s at 100 Hz, all fresh
    t += 10 * kMs;
    ports.next.states.push_back(hover(t));
    ports.next.heartbeats.push_back(beat(t));
    node.step(t);
  }
  EXPECT_EQ(ports.published.size(), 10u);
  EXPECT_EQ(ports.published.back().second.state, SafetyState::kNominal);
  // vehicle/state stops: the transition to FAILSAFE is published in the tick it happens,
  // not at the next period.
  const std::size_t before = ports.published.size();
  std::int64_t failsafe_t = 0;
  for (int i = 0; i < 30 && failsafe_t == 0; ++i) {
    t += 10 * kMs;
    ports.next.heartbeats.push_back(beat(t));
    node.step(t);
    if (node.decision().transitioned) failsafe_t = t;
  }
  ASSERT_NE(failsafe_t, 0);
  ASSERT_GT(ports.published.size(), before);
  EXPECT_EQ(ports.published.back().first, failsafe_t);
  EXPECT_EQ(ports.published.back().second.state, SafetyState::kFailsafe);
  EXPECT_EQ(ports.published.back().second.cause, safety::rule_bit(safety::SafetyRule::kStaleData));
}

// The process's tick starts, is preempted, and reads a controller's STOPPING heartbeat that was
// sent after the tick began: the FAILSAFE it causes is stamped at the read, after its cause,
// not at the tick's start (the flight report ends a flight at the mixer's STOPPING heartbeat
// and must not find the monitor's reaction to it inside the flight). In lockstep (no clock)
// the stamp is the step's time.
TEST(SafetyMonitorNode, ADecisionIsStampedAfterTheInputsItReadNotAtTheTicksStart) {
  runtime::ManualClock clock(0);
  FakePorts ports;
  ports.clock = &clock;
  ports.read_takes_ns = 5 * kMs;
  auto cfg = quiet();
  cfg.publish_period_s = 0.001;  // every tick
  SafetyMonitorNode node(ports, cfg, &clock);
  std::int64_t t = 0;
  for (int i = 0; i < 10; ++i) {
    t = clock.now_ns() + 10 * kMs;
    clock.sleep_until(t);
    ports.next.states.push_back(hover(t));
    ports.next.heartbeats.push_back(beat(t));
    node.step(t);
    ASSERT_EQ(ports.published.back().first, t + 5 * kMs);
  }
  ASSERT_EQ(node.decision().state, SafetyState::kNominal);
  t = clock.now_ns() + 10 * kMs;
  clock.sleep_until(t);
  auto stopping = beat(t + 2 * kMs);  // sent while the tick that started at t waited for the CPU
  stopping.health = 3;
  ports.next.states.push_back(hover(t));
  ports.next.heartbeats.push_back(stopping);
  node.step(t);
  ASSERT_NE(node.decision().state, SafetyState::kNominal);
  EXPECT_NE(node.decision().reason.find("controller STOPPING"), std::string::npos) << node.decision().reason;
  EXPECT_GT(ports.published.back().first, static_cast<std::int64_t>(stopping.timestamp_sample));
  EXPECT_EQ(ports.published.back().first, t + 5 * kMs);

  FakePorts lockstep;
  SafetyMonitorNode stepped(lockstep, cfg);
  lockstep.next.states.push_back(hover(10 * kMs));
  stepped.step(10 * kMs);
  EXPECT_EQ(lockstep.published.back().first, 10 * kMs);
}

TEST(SafetyMonitorNode, DeadlineMissedStatusFromThePortGoesToTheRules) {
  FakePorts ports;
  auto cfg = quiet();
  cfg.rules.stale_data.vehicle_state_s = 1.0;  // only the DDS status can trip it this fast
  SafetyMonitorNode node(ports, cfg);
  std::int64_t t = 0;
  for (int i = 0; i < 10; ++i) {
    t += 10 * kMs;
    ports.next.states.push_back(hover(t));
    ports.next.heartbeats.push_back(beat(t));
    ports.next.readers[static_cast<std::size_t>(WatchedTopic::kVehicleState)] = safety::ReaderStatus{0, 1};
    node.step(t);
  }
  ASSERT_EQ(node.decision().state, SafetyState::kNominal);
  t += 10 * kMs;
  ports.next.readers[static_cast<std::size_t>(WatchedTopic::kVehicleState)] = safety::ReaderStatus{3, 1};
  node.step(t);
  EXPECT_EQ(node.decision().state, SafetyState::kFailsafe);
  EXPECT_NE(node.decision().reason.find("DDS deadline missed"), std::string::npos) << node.decision().reason;
}

TEST(SafetyMonitorNode, NonFiniteSamplesAreCountedInTheHeartbeatAndNeverUsed) {
  FakePorts ports;
  auto cfg = quiet();
  cfg.status_period_s = 0.5;
  SafetyMonitorNode node(ports, cfg);
  std::int64_t t = 0;
  for (int i = 0; i < 100; ++i) {
    t += 10 * kMs;
    auto s = hover(t);
    if (i == 20) s.q[3] = std::numeric_limits<double>::quiet_NaN();
    ports.next.states.push_back(s);
    ports.next.heartbeats.push_back(beat(t));
    if (i == 40)
      ports.next.generic.push_back({WatchedTopic::kControlWrench, {static_cast<std::uint64_t>(t), {INFINITY}}});
    node.step(t);
    if (i == 20 || i == 40) {
      EXPECT_EQ(node.decision().state, SafetyState::kFailsafe);
    }
  }
  EXPECT_EQ(node.decision().non_finite_samples, 2u);
  EXPECT_EQ(node.engine().non_finite(WatchedTopic::kVehicleState), 1u);
  EXPECT_EQ(node.engine().non_finite(WatchedTopic::kControlWrench), 1u);
  ASSERT_GE(ports.beats.size(), 2u);
  EXPECT_EQ(ports.beats.back().rejected_inputs, 2u);
  EXPECT_EQ(ports.beats.back().health, 0);
  EXPECT_FALSE(node.engine().rule(safety::SafetyRule::kTilt).active);
}

TEST(SafetyMonitorNode, HeartbeatAtItsPeriodAndAFinalStoppingOne) {
  FakePorts ports;
  auto cfg = quiet();
  cfg.status_period_s = 0.25;
  SafetyMonitorNode node(ports, cfg);
  std::int64_t t = 0;
  for (int i = 0; i < 100; ++i) node.step(t += 10 * kMs);
  EXPECT_EQ(ports.beats.size(), 4u);
  node.stop(t + kMs);
  EXPECT_EQ(ports.final_beats, 1);
  EXPECT_EQ(ports.beats.back().health, 3);
}

TEST(SafetyMonitorNode, MixerStateGatesArmedOnlyRules) {
  FakePorts ports;
  auto cfg = quiet();
  cfg.rules.saturation.limit_s = 0.1;
  SafetyMonitorNode node(ports, cfg);
  std::int64_t t = 0;
  const auto tick = [&](std::uint8_t mixer_state) {
    t += 10 * kMs;
    ports.next.states.push_back(hover(t));
    ports.next.heartbeats.push_back(beat(t));
    ports.next.allocations.push_back({static_cast<std::uint64_t>(t), {0, 0, 0.2, 0}, true});
    ports.next.mixers.push_back({1, mixer_state});
    node.step(t);
  };
  for (int i = 0; i < 50; ++i) tick(0);
  EXPECT_EQ(node.decision().state, SafetyState::kNominal) << "DISARMED: saturation not evaluated";
  for (int i = 0; i < 50; ++i) tick(1);
  EXPECT_EQ(node.decision().state, SafetyState::kWarning);
}

TEST(SafetyMonitorNode, InconsistentRulesAreRefused) {
  FakePorts ports;
  auto cfg = quiet();
  cfg.rules.swing_angle.clear_deg = cfg.rules.swing_angle.limit_deg + 5.0;  // clear above the limit
  EXPECT_THROW(SafetyMonitorNode(ports, cfg), std::invalid_argument);
}

}  // namespace
}  // namespace antiswing::safety_monitor
