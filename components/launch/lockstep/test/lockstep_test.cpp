// The shipped sim graph (deploy/graphs/sim.yaml) composed in one process: it arms, hovers,
// is deterministic, and its failsafe paths are the nodes' own.
#include "antiswing/lockstep/lockstep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "antiswing/bus/topics.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/runtime/filesystem.hpp"

namespace antiswing::lockstep {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = ANTISWING_SOURCE_DIR;

std::int64_t ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

/// sim.yaml with its scenario's timeline cleared (a plain hover), `duration` s of flight.
GraphSetup hover_setup(double duration = 30.0) {
  GraphSetup s = load_graph_setup(kRoot, "deploy/graphs/sim.yaml");
  s.simulator->scenario.events.clear();
  s.simulator->scenario.duration = duration;
  return s;
}

OperatorOptions op_for(const GraphSetup& s) { return {.setpoint = s.simulator->scenario.target()}; }

/// Runs until the mixer is ARMED (at most 20 s of simulated time); false if it never was.
bool arm(LockstepGraph& g) {
  const std::int64_t end = g.now() + ns(20.0);
  while (!g.armed_at() && g.now() < end) g.step();
  return g.armed_at().has_value();
}

TEST(Lockstep, LoadsEveryComponentOfTheSimGraphFromItsConfigFile) {
  const GraphSetup s = load_graph_setup(kRoot, "deploy/graphs/sim.yaml");
  EXPECT_TRUE(s.simulator && s.mocap_bridge && s.swing_sensor && s.estimator && s.controller && s.mixer &&
              s.safety_monitor);
  EXPECT_EQ(s.order.size(), 7u);
  EXPECT_EQ(s.controller->cfg.controller, "anti_swing");
}

// hil.yaml's emulated hardware: the mixer writes the PWM directory the simulator reads back, the
// simulator writes the FIFO the swing sensor reads, and both are on a memory filesystem, as sysfs
// and an evdev device node are. On ext4 (the repository's runs/, before) every PWM write went
// through the journal: the mixer's 250 Hz loop stalled for up to 0.66 s and the vehicle fell.
TEST(Lockstep, HilGraphsEmulatedHardwarePathsMatchAndAreOnAMemoryFilesystem) {
  const GraphSetup s = load_graph_setup(kRoot, "deploy/graphs/hil.yaml");
  ASSERT_TRUE(s.simulator && s.mixer && s.swing_sensor);
  const auto& sim = s.simulator->cfg;
  const auto& mixer = s.mixer->cfg;
  const auto& swing = *s.swing_sensor;
  EXPECT_EQ(mixer.output, "pwm");
  EXPECT_TRUE(mixer.pwm.create_dirs);
  ASSERT_TRUE(sim.rotor_pwm.enabled);
  EXPECT_EQ(sim.rotor_pwm.pwm.root, mixer.pwm.root);
  EXPECT_EQ(sim.rotor_pwm.pwm.chip, mixer.pwm.chip);
  EXPECT_EQ(sim.rotor_pwm.pwm.channels, mixer.pwm.channels);
  EXPECT_EQ(swing.source, "evdev");
  EXPECT_EQ(swing.device_path, sim.swing_fifo.path);
  for (const std::string& path : {mixer.pwm.root, sim.swing_fifo.path}) {
    const fs::path p = fs::path(path).is_absolute() ? fs::path(path) : kRoot / path;  // the launcher's --root
    const auto f = runtime::filesystem_of(p);
    ASSERT_TRUE(f.has_value()) << p;
    EXPECT_TRUE(f->memory) << p << " is on " << f->name;
    EXPECT_FALSE(runtime::emulation_path_warning("path", p).has_value());
  }
}

TEST(Lockstep, ArmsOnceNominalAndHovers) {
  const GraphSetup s = hover_setup();
  LockstepGraph g(s, op_for(s));
  ASSERT_TRUE(arm(g)) << "safety " << (g.safety_state() ? int(*g.safety_state()) : -1);
  EXPECT_EQ(g.safety_state(), msg::SAFETY_NOMINAL);
  // The NatNet bytes went simulator -> bridge through the in-memory datagram port.
  EXPECT_GT(g.simulator()->counters().natnet_frames, 0u);
  EXPECT_GT(g.mocap_bridge()->core().counters().poses, 0u);
  g.run_until(*g.armed_at() + ns(8.0));
  const auto& sim = g.simulator()->simulation();
  EXPECT_FALSE(g.simulator()->holding());
  EXPECT_GT(sim.scenario_time(), 7.5);
  const Vector3d target = s.simulator->scenario.target().p_WB;
  const Vector3d p = sim.truth().q.head<3>();
  EXPECT_LT((p - target).norm(), 0.05) << p.transpose();
  EXPECT_EQ(g.mixer()->state(), mixer::ArmingState::kArmed);
  EXPECT_EQ(g.safety_state(), msg::SAFETY_NOMINAL);
  EXPECT_EQ(g.controller()->stats().stale_episodes, 0u);
}

TEST(Lockstep, SameSetupSameFlightBitForBit) {
  const GraphSetup s = hover_setup();
  LockstepGraph a(s, op_for(s));
  LockstepGraph b(s, op_for(s));
  a.run_until(a.now() + ns(6.0));
  b.run_until(b.now() + ns(6.0));
  ASSERT_TRUE(a.armed_at());
  EXPECT_EQ(a.armed_at(), b.armed_at());
  EXPECT_EQ(a.simulator()->simulation().truth().q, b.simulator()->simulation().truth().q);
  EXPECT_EQ(a.simulator()->simulation().truth().qd, b.simulator()->simulation().truth().qd);
  EXPECT_EQ(a.bus().publish_count("control/wrench"), b.bus().publish_count("control/wrench"));
  GraphSetup other = s;
  other.simulator->scenario.seed += 1;
  LockstepGraph c(other, op_for(other));
  c.run_until(c.now() + ns(6.0));
  EXPECT_NE(a.simulator()->simulation().truth().q, c.simulator()->simulation().truth().q);
}

TEST(Lockstep, TheControllerFallingSilentIsAFailsafeOfTheMonitorAndTheMixer) {
  const GraphSetup s = hover_setup();
  LockstepGraph g(s, op_for(s));
  ASSERT_TRUE(arm(g));
  g.run_until(*g.armed_at() + ns(2.0));
  ASSERT_EQ(g.mixer()->state(), mixer::ArmingState::kArmed);
  const std::int64_t t_kill = g.now();
  EXPECT_EQ(g.failsafe_reason(), "") << "flying: no failsafe yet";
  g.stop_component("controller");  // kill -9
  std::optional<std::int64_t> mixer_failsafe, monitor_failsafe;
  while (g.now() < t_kill + ns(1.0)) {
    g.step();
    if (!mixer_failsafe && g.mixer()->state() == mixer::ArmingState::kFailsafe) mixer_failsafe = g.now();
    if (!monitor_failsafe && g.safety_state() && *g.safety_state() >= msg::SAFETY_FAILSAFE) monitor_failsafe = g.now();
  }
  ASSERT_TRUE(mixer_failsafe) << "mixer " << mixer::to_string(g.mixer()->state());
  ASSERT_TRUE(monitor_failsafe);
  // The mixer's command timeout (0.1 s in config/mixer.yaml) and the monitor's stale rule.
  EXPECT_LE(*mixer_failsafe - t_kill, ns(0.15));
  EXPECT_LE(*monitor_failsafe - t_kill, ns(0.6));
  // Why the mixer left ARMED, as the eval reports it for a failsafe landing.
  EXPECT_EQ(g.failsafe_reason().rfind("mixer FAILSAFE (", 0), 0u) << g.failsafe_reason();
  // The descent profile ends with the rotors stopped: the mixer disarms on its own.
  g.run_until(t_kill + ns(5.0));
  EXPECT_NE(g.mixer()->state(), mixer::ArmingState::kArmed);
  EXPECT_NE(g.mixer()->state(), mixer::ArmingState::kFailsafe);
}

TEST(Lockstep, ARealLossOfMocapTrackingFailsSafeOneSecondAfterTheLastPose) {
  // The body leaves the cameras for good: the bridge keeps streaming frames with
  // tracking_valid = false (what Motive sends for an occluded rigid body), so the stream is not
  // stale and the loss is the estimator's to declare. It dead-reckons on the IMU for
  // pose_timeout_s (1.0 s, config/estimator.yaml) after the newest tracked pose's sample time,
  // then vehicle/state is not valid and the monitor's estimator rule fails safe within its
  // next evaluation (100 Hz) and vehicle/state's next sample.
  const GraphSetup s = hover_setup();
  LockstepGraph g(s, op_for(s));
  ASSERT_TRUE(arm(g));
  const double timeout = s.estimator->filter.pose_timeout_s;
  ASSERT_GE(timeout, 0.5);  // the envelope's chained occlusion bursts (0.5 s) are flown through
  std::optional<std::int64_t> last_tracked;
  auto seen = g.bus().subscriber(bus::topics::kMocapPose);
  seen.on_sample([&](const msg::MocapPose& m) {
    if (m.tracking_valid()) last_tracked = static_cast<std::int64_t>(m.timestamp_sample());
  });
  while (g.now() < *g.armed_at() + ns(3.0)) {
    g.step();
    seen.poll();
  }
  ASSERT_EQ(g.safety_state(), msg::SAFETY_NOMINAL);
  ASSERT_TRUE(last_tracked);
  g.stop_component("mocap_bridge");
  auto untracked = g.bus().publisher(bus::topics::kMocapPose);
  const std::int64_t t_loss = g.now(), frame = ns(1.0 / 120.0);
  std::int64_t next_frame = t_loss;
  std::optional<std::int64_t> monitor_failsafe;
  while (g.now() < t_loss + ns(timeout + 0.5) && !monitor_failsafe) {
    if (g.now() >= next_frame) {
      msg::MocapPose m;
      m.timestamp_sample(static_cast<std::uint64_t>(g.now()));
      m.timestamp(static_cast<std::uint64_t>(g.now()));
      m.q_WB({1.0, 0.0, 0.0, 0.0});
      m.tracking_valid(false);
      untracked.publish(m);
      next_frame += frame;
    }
    g.step();
    if (g.safety_state() && *g.safety_state() >= msg::SAFETY_FAILSAFE) monitor_failsafe = g.now();
  }
  ASSERT_TRUE(monitor_failsafe) << "no failsafe within " << timeout + 0.5 << " s of the loss";
  EXPECT_GE(*monitor_failsafe - *last_tracked, ns(timeout));         // dead-reckoned until the timeout
  EXPECT_LE(*monitor_failsafe - *last_tracked, ns(timeout + 0.05));  // and not longer
  g.run_until(g.now() + ns(0.2));
  EXPECT_NE(g.failsafe_reason().find("estimator: vehicle/state"), std::string::npos) << g.failsafe_reason();
}

TEST(Lockstep, AGraphLatencyDelaysTheTopic) {
  GraphSetup s = hover_setup();
  s.graph.latencies.push_back({"vehicle/state", 0.03});
  LockstepGraph g(s, op_for(s));
  auto sub = g.bus().subscriber(bus::topics::kVehicleState);
  g.run_until(g.now() + ns(3.0));
  std::int64_t min_age = ns(10.0);
  for (int i = 0; i < 200; ++i) {
    g.step();
    sub.on_sample([&](const msg::VehicleState& v) {
      min_age = std::min(min_age, g.now() - static_cast<std::int64_t>(v.timestamp()));
    });
    sub.poll();
  }
  EXPECT_GT(min_age, ns(0.03));
}

TEST(Lockstep, AKindWithoutAnInMemoryTwinIsRefused) {
  const fs::path dir = fs::temp_directory_path() / ("antiswing_lockstep_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "g.yaml") << "name: g\ndescription: d\ncomponents:\n"
                                   "  - {name: hb, kind: heartbeat, binary: antiswing-heartbeat}\n";
  EXPECT_THROW(load_graph_setup(dir, "g.yaml"), std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace antiswing::lockstep
