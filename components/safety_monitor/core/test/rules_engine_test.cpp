// Unit tests of the safety rules engine: per rule that it triggers, that it clears only
// through its hysteresis band and after its clear time, the state machine's minimum dwell,
// and that the most severe active rule decides the state. Time is an argument: no clock.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/safety/rules_engine.hpp"

namespace antiswing::safety {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Only the rule under test has inputs that can violate it: no staleness, no heartbeats.
SafetyConfig quiet_config() {
  SafetyConfig c;
  c.min_dwell_s = 0.5;
  c.startup_grace_s = 0.0;
  c.latch_kill = false;
  auto& s = c.stale_data;
  s.mocap_pose_s = s.imu_s = s.swing_s = s.vehicle_state_s = s.control_wrench_s = s.motors_s = s.allocation_s = 0.0;
  c.liveness.components.clear();
  // The swing thresholds these tests were written for (the shipped ones are wider: config.hpp).
  c.swing_angle.limit_deg = 30.0;
  c.swing_angle.clear_deg = 20.0;
  c.swing_rate.common.severity = "failsafe";
  c.swing_rate.limit_deg_s = 120.0;
  c.swing_rate.clear_deg_s = 80.0;
  return c;
}

StateSample hover(std::uint64_t ts) {
  StateSample s;
  s.timestamp_sample = ts;
  s.q[2] = 1.0;
  return s;
}

/// Drives an engine at 100 Hz; `feed(t_ns)` delivers samples before each update.
class Harness {
 public:
  explicit Harness(const SafetyConfig& cfg) : engine(cfg) {}
  /// Steps for `duration_ms`, feeding `feed` every tick; returns the last decision.
  Decision run(std::int64_t duration_ms, const std::function<void(std::int64_t)>& feed = {}) {
    const std::int64_t end = t + duration_ms * kMs;
    while (t < end) {
      t += 10 * kMs;
      if (feed) feed(t);
      last = engine.update(t);
      if (last.transitioned) ++transitions_seen;
    }
    return last;
  }
  /// A hover vehicle/state stamped now plus `modify`.
  std::function<void(std::int64_t)> state(const std::function<void(StateSample&)>& modify = {}) {
    return [this, modify](std::int64_t now) {
      auto s = hover(static_cast<std::uint64_t>(now));
      if (modify) modify(s);
      engine.on_state(now, s);
    };
  }
  RulesEngine engine;
  std::int64_t t = 1'000 * kMs;
  Decision last;
  int transitions_seen = 0;
};

TEST(RulesEngine, NominalWithoutViolations) {
  Harness h(quiet_config());
  const auto d = h.run(1000, h.state());
  EXPECT_EQ(d.state, SafetyState::kNominal);
  EXPECT_EQ(d.violated, 0u);
  EXPECT_EQ(d.worst_rule, kNoRule);
  EXPECT_EQ(d.reason, "");
  EXPECT_EQ(h.transitions_seen, 0);
}

TEST(RulesEngine, GeofenceTriggersHoldsInTheBandClearsAfterClearTimeAndDwell) {
  auto cfg = quiet_config();
  cfg.geofence.max_W = {3.0, 3.0, 3.0};
  cfg.geofence.clear_margin_m = 0.2;
  cfg.geofence.common.clear_time_s = 0.3;
  Harness h(cfg);
  h.run(100, h.state([](StateSample& s) { s.q[0] = 2.5; }));
  EXPECT_EQ(h.last.state, SafetyState::kNominal);

  auto d = h.run(20, h.state([](StateSample& s) { s.q[0] = 3.1; }));
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_TRUE(d.transitioned || h.transitions_seen == 1);
  EXPECT_EQ(d.cause, rule_bit(SafetyRule::kGeofence));
  EXPECT_EQ(d.worst_rule, static_cast<std::uint8_t>(SafetyRule::kGeofence));
  EXPECT_NEAR(d.worst_value, 0.1, 1e-9);
  EXPECT_NE(d.reason.find("geofence"), std::string::npos) << d.reason;

  // Back inside, but by less than the margin: the rule stays active however long.
  d = h.run(2000, h.state([](StateSample& s) { s.q[0] = 2.9; }));
  EXPECT_TRUE(h.engine.rule(SafetyRule::kGeofence).active);
  EXPECT_EQ(d.state, SafetyState::kFailsafe);

  // Inside by the margin: released after clear_time_s (0.3 s), not before.
  d = h.run(250, h.state([](StateSample& s) { s.q[0] = 2.7; }));
  EXPECT_TRUE(h.engine.rule(SafetyRule::kGeofence).active);
  d = h.run(100, h.state([](StateSample& s) { s.q[0] = 2.7; }));
  EXPECT_FALSE(h.engine.rule(SafetyRule::kGeofence).active);
  EXPECT_EQ(d.state, SafetyState::kNominal);  // min_dwell_s (0.5 s) has long passed
  EXPECT_EQ(d.previous, SafetyState::kFailsafe);
  EXPECT_EQ(h.transitions_seen, 2);
}

TEST(RulesEngine, GeofenceUsesMocapPoseToo) {
  Harness h(quiet_config());
  const auto d = h.run(50, [&](std::int64_t now) {
    h.state()(now);
    PoseSample p;
    p.timestamp_sample = static_cast<std::uint64_t>(now);
    p.p_WB = {0.0, 0.0, 3.5};
    h.engine.on_pose(now, p);
  });
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_NE(d.reason.find("mocap/pose"), std::string::npos) << d.reason;
}

TEST(RulesEngine, TiltNeedsItsTriggerTimeAndIsKillByDefault) {
  auto cfg = quiet_config();
  ASSERT_EQ(cfg.tilt.common.severity, "kill");
  cfg.tilt.common.trigger_time_s = 0.1;
  cfg.tilt.common.clear_time_s = 0.2;
  Harness h(cfg);
  const auto tilted = [](double deg) { return [deg](StateSample& s) { s.q[3] = deg * kDeg; }; };
  // A spike shorter than the trigger time: never active.
  h.run(50, h.state(tilted(70)));
  h.run(100, h.state(tilted(10)));
  EXPECT_EQ(h.engine.rule(SafetyRule::kTilt).activations, 0u);
  EXPECT_EQ(h.last.state, SafetyState::kNominal);
  // Sustained: KILL.
  auto d = h.run(150, h.state(tilted(70)));
  EXPECT_EQ(d.state, SafetyState::kKill);
  EXPECT_NEAR(d.worst_value, 70 * kDeg, 1e-9);
  EXPECT_NEAR(d.worst_limit, 60 * kDeg, 1e-9);
  // 50 deg is in the band [45, 60]: stays.
  h.run(1000, h.state(tilted(50)));
  EXPECT_EQ(h.last.state, SafetyState::kKill);
  // Below 45 deg for 0.2 s: released (latch_kill false here).
  d = h.run(300, h.state(tilted(30)));
  EXPECT_EQ(d.state, SafetyState::kNominal);
}

TEST(RulesEngine, KillIsLatchedWhenConfigured) {
  auto cfg = quiet_config();
  cfg.latch_kill = true;
  Harness h(cfg);
  h.run(300, h.state([](StateSample& s) { s.q[4] = 80 * kDeg; }));
  ASSERT_EQ(h.last.state, SafetyState::kKill);
  const auto d = h.run(5000, h.state());
  EXPECT_FALSE(h.engine.rule(SafetyRule::kTilt).active);
  EXPECT_EQ(d.state, SafetyState::kKill);
  EXPECT_NE(d.reason.find("latched"), std::string::npos) << d.reason;
}

TEST(RulesEngine, PositionErrorOnlyWithASetpointAndOnlyWhileArmed) {
  auto cfg = quiet_config();
  cfg.position_error.common.trigger_time_s = 0.0;
  Harness h(cfg);
  const auto far = h.state([](StateSample& s) { s.q[0] = 2.0; });
  h.run(200, far);
  EXPECT_EQ(h.last.state, SafetyState::kNominal) << "no set-point yet";
  SetpointSample sp;
  sp.p_WB = {0.0, 0.0, 1.0};
  h.engine.on_setpoint(h.t, sp);
  h.run(200, far);
  EXPECT_EQ(h.last.state, SafetyState::kNominal) << "armed_only: the mixer is not armed";
  h.engine.on_mixer(h.t, {.timestamp_sample = 1, .state = 1});
  auto d = h.run(20, far);
  EXPECT_EQ(d.state, SafetyState::kWarning);
  EXPECT_NEAR(d.worst_value, 2.0, 1e-9);
  // 0.8 m is between clear_m 0.7 and limit_m 1.0: still active.
  h.run(3000, h.state([](StateSample& s) { s.q[0] = 0.8; }));
  EXPECT_EQ(h.last.state, SafetyState::kWarning);
  d = h.run(1100, h.state([](StateSample& s) { s.q[0] = 0.5; }));
  EXPECT_EQ(d.state, SafetyState::kNominal);
}

TEST(RulesEngine, SwingAngleFromTheSwingSensorTriggersFailsafeAndClearsThroughTheBand) {
  auto cfg = quiet_config();
  cfg.swing_angle.common.trigger_time_s = 0.05;
  cfg.swing_angle.common.clear_time_s = 1.0;
  Harness h(cfg);
  const auto swing = [&h](double ax_deg, double ay_deg) {
    return [&h, ax_deg, ay_deg](std::int64_t now) {
      SwingSample s;
      s.timestamp_sample = static_cast<std::uint64_t>(now);
      s.alpha_x = ax_deg * kDeg;
      s.alpha_y = ay_deg * kDeg;
      h.engine.on_swing(now, s);
    };
  };
  h.run(200, swing(20, 20));  // |alpha| = 28.3 deg < 30
  EXPECT_EQ(h.last.state, SafetyState::kNominal);
  auto d = h.run(100, swing(25, 25));  // 35.4 deg
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_EQ(d.worst_rule, static_cast<std::uint8_t>(SafetyRule::kSwingAngle));
  EXPECT_NEAR(d.worst_value, std::hypot(25.0, 25.0) * kDeg, 1e-9);
  h.run(3000, swing(18, 0));  // in the band (20, 30]? 18 < 20: clears after 1 s
  EXPECT_EQ(h.last.state, SafetyState::kNominal);
  h.run(100, swing(40, 0));
  ASSERT_EQ(h.last.state, SafetyState::kFailsafe);
  h.run(3000, swing(25, 0));  // in the band: held
  EXPECT_EQ(h.last.state, SafetyState::kFailsafe);
  h.run(900, swing(5, 0));
  EXPECT_EQ(h.last.state, SafetyState::kFailsafe) << "clear_time_s is 1 s";
  h.run(200, swing(5, 0));
  EXPECT_EQ(h.last.state, SafetyState::kNominal);
}

// The shipped swing limits (the defaults of config.hpp, as in config/safety_monitor.yaml): a
// 40 deg swing (above the thesis's push) flies on, a fast swing only warns, 75 deg lands.
TEST(RulesEngine, ShippedSwingLimitsLandOnlyAbove70DegAndWarnOnRate) {
  auto cfg = quiet_config();
  const SafetyConfig shipped;
  cfg.swing_angle = shipped.swing_angle;
  cfg.swing_rate = shipped.swing_rate;
  Harness h(cfg);
  EXPECT_EQ(h.run(500, h.state([](StateSample& s) { s.q[6] = 40 * kDeg; })).state, SafetyState::kNominal);
  auto d = h.run(500, h.state([](StateSample& s) {
    s.q[6] = 20 * kDeg;
    s.qd[6] = 500 * kDeg;
  }));
  EXPECT_EQ(d.state, SafetyState::kWarning);
  EXPECT_EQ(d.worst_rule, static_cast<std::uint8_t>(SafetyRule::kSwingRate));
  d = h.run(500, h.state([](StateSample& s) { s.q[6] = 75 * kDeg; }));
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_EQ(d.worst_rule, static_cast<std::uint8_t>(SafetyRule::kSwingAngle));
}

TEST(RulesEngine, SwingSamplesMarkedInvalidAreNotUsed) {
  Harness h(quiet_config());
  h.run(500, [&h](std::int64_t now) {
    SwingSample s;
    s.timestamp_sample = static_cast<std::uint64_t>(now);
    s.alpha_x = 1.0;
    s.valid = false;
    h.engine.on_swing(now, s);
  });
  EXPECT_EQ(h.last.state, SafetyState::kNominal);
}

TEST(RulesEngine, SwingRateFromTheEstimatorTriggersAndClears) {
  auto cfg = quiet_config();
  cfg.swing_rate.common.clear_time_s = 0.2;
  Harness h(cfg);
  auto d = h.run(200, h.state([](StateSample& s) { s.qd[7] = 150 * kDeg; }));
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_EQ(d.worst_rule, static_cast<std::uint8_t>(SafetyRule::kSwingRate));
  h.run(2000, h.state([](StateSample& s) { s.qd[7] = 100 * kDeg; }));  // band (80, 120]
  EXPECT_EQ(h.last.state, SafetyState::kFailsafe);
  d = h.run(300, h.state([](StateSample& s) { s.qd[7] = 10 * kDeg; }));
  EXPECT_EQ(d.state, SafetyState::kNominal);
}

TEST(RulesEngine, StaleWhenSamplesStopAndFreshAgainAfterClearTime) {
  auto cfg = quiet_config();
  cfg.stale_data.vehicle_state_s = 0.1;
  cfg.stale_data.common.clear_time_s = 0.2;
  cfg.min_dwell_s = 0.0;
  Harness h(cfg);
  h.run(500, h.state());
  EXPECT_EQ(h.last.state, SafetyState::kNominal);
  auto d = h.run(100);  // nothing for 0.1 s: not yet (age == timeout)
  EXPECT_EQ(d.state, SafetyState::kNominal);
  d = h.run(20);
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_NE(d.reason.find("vehicle/state"), std::string::npos) << d.reason;
  h.run(150, h.state());
  EXPECT_EQ(h.last.state, SafetyState::kFailsafe) << "clear_time_s 0.2 s";
  d = h.run(100, h.state());
  EXPECT_EQ(d.state, SafetyState::kNominal);
}

TEST(RulesEngine, RepeatedSamplesDoNotCountAsFresh) {
  auto cfg = quiet_config();
  cfg.stale_data.vehicle_state_s = 0.1;
  cfg.stale_data.check_sample_age = false;  // receipt time only: the duplicate check alone
  Harness h(cfg);
  h.run(100, h.state());
  const auto same = hover(static_cast<std::uint64_t>(h.t));
  const auto d = h.run(300, [&h, &same](std::int64_t now) { h.engine.on_state(now, same); });
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
}

TEST(RulesEngine, OldTimestampSampleIsStale) {
  auto cfg = quiet_config();
  cfg.stale_data.vehicle_state_s = 0.1;
  Harness h(cfg);
  // New samples keep arriving, but each was sampled 0.3 s ago (a lagging pipeline).
  const auto d = h.run(
      300, [&h](std::int64_t now) { h.engine.on_state(now, hover(static_cast<std::uint64_t>(now - 300 * kMs))); });
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_NE(d.reason.find("sample too old"), std::string::npos) << d.reason;
}

TEST(RulesEngine, DeadlineMissedIsStaleUntilTheNextSample) {
  auto cfg = quiet_config();
  cfg.stale_data.vehicle_state_s = 0.5;  // longer than the gap: only the DDS status can tell
  cfg.stale_data.common.clear_time_s = 0.0;
  cfg.min_dwell_s = 0.0;
  Harness h(cfg);
  h.run(100, h.state());
  h.engine.on_reader_status(h.t, WatchedTopic::kVehicleState, {.deadline_missed_total = 1, .alive_writers = 1});
  auto d = h.run(10);
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_NE(d.reason.find("deadline"), std::string::npos) << d.reason;
  // The same cumulative count again: nothing new; the next sample ends it.
  h.engine.on_reader_status(h.t, WatchedTopic::kVehicleState, {.deadline_missed_total = 1, .alive_writers = 1});
  d = h.run(10, h.state());
  EXPECT_EQ(d.state, SafetyState::kNominal);
}

TEST(RulesEngine, NeverSeenTopicIsStaleAfterTheStartupGrace) {
  auto cfg = quiet_config();
  cfg.startup_grace_s = 1.0;
  cfg.stale_data.control_wrench_s = 0.1;
  Harness h(cfg);
  // Inside the grace (1 s + its 0.1 s timeout) the topic is not missing yet, but the monitor is
  // not NOMINAL either: nothing may arm before it has seen every watched stream once.
  h.run(1000);
  EXPECT_EQ(h.last.state, SafetyState::kWarning);
  EXPECT_NE(h.last.reason.find("starting: waiting for control/wrench"), std::string::npos) << h.last.reason;
  EXPECT_EQ(h.last.worst_rule, static_cast<std::uint8_t>(SafetyRule::kStaleData));
  const auto d = h.run(200);
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_NE(d.reason.find("control/wrench never received"), std::string::npos) << d.reason;
}

TEST(RulesEngine, GenericTopicsRefreshStaleness) {
  auto cfg = quiet_config();
  cfg.stale_data.control_wrench_s = 0.1;
  Harness h(cfg);
  const auto d = h.run(2000, [&h](std::int64_t now) {
    h.engine.on_generic(now, WatchedTopic::kControlWrench,
                        {.timestamp_sample = static_cast<std::uint64_t>(now), .values = {9.0, 0, 0, 0}});
  });
  EXPECT_EQ(d.state, SafetyState::kNominal);
}

HeartbeatSample beat(std::int64_t now, const std::string& name, std::uint8_t health = 0) {
  HeartbeatSample b;
  b.timestamp_sample = static_cast<std::uint64_t>(now);
  b.name = name;
  b.health = health;
  return b;
}

TEST(RulesEngine, LivenessMissingHeartbeatErrorAndStopping) {
  auto cfg = quiet_config();
  cfg.liveness.components = {{"controller", 0.5}, {"mixer", 0.5}};
  cfg.liveness.common.clear_time_s = 0.1;
  cfg.min_dwell_s = 0.0;
  Harness h(cfg);
  const auto both = [&h](std::uint8_t controller_health) {
    return [&h, controller_health](std::int64_t now) {
      h.engine.on_heartbeat(now, beat(now, "controller", controller_health));
      h.engine.on_heartbeat(now, beat(now, "mixer"));
    };
  };
  h.run(1000, both(0));
  EXPECT_EQ(h.last.state, SafetyState::kNominal);
  auto d = h.run(50, both(2));
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_NE(d.reason.find("controller HEALTH_ERROR"), std::string::npos) << d.reason;
  h.run(200, both(1));  // DEGRADED is not a liveness failure
  EXPECT_EQ(h.last.state, SafetyState::kNominal);
  d = h.run(50, both(3));
  EXPECT_NE(d.reason.find("controller STOPPING"), std::string::npos) << d.reason;
  h.run(200, both(0));
  ASSERT_EQ(h.last.state, SafetyState::kNominal);
  // The mixer falls silent: missing after its 0.5 s timeout.
  const auto controller_only = [&h](std::int64_t now) { h.engine.on_heartbeat(now, beat(now, "controller")); };
  h.run(450, controller_only);
  EXPECT_EQ(h.last.state, SafetyState::kNominal);
  d = h.run(100, controller_only);
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_NE(d.reason.find("mixer no heartbeat"), std::string::npos) << d.reason;
}

TEST(RulesEngine, LivenessNeverSeenComponentAfterGrace) {
  auto cfg = quiet_config();
  cfg.startup_grace_s = 1.0;
  cfg.liveness.components = {{"estimator", 1.0}};
  Harness h(cfg);
  h.run(1900);
  EXPECT_EQ(h.last.state, SafetyState::kWarning) << "waiting inside the grace";
  h.run(200);
  EXPECT_EQ(h.last.state, SafetyState::kFailsafe);
  EXPECT_NE(h.last.reason.find("estimator no heartbeat"), std::string::npos) << h.last.reason;
}

// The start-up WARNING ends once every required heartbeat and stream has been seen (here long
// after min_dwell_s, so at once).
TEST(RulesEngine, StartupWaitsUntilEveryHeartbeatAndStreamWasSeenOnce) {
  auto cfg = quiet_config();
  cfg.startup_grace_s = 8.0;
  cfg.stale_data.control_wrench_s = 0.1;
  cfg.liveness.components = {{"controller", 3.0}, {"estimator", 3.0}};
  Harness h(cfg);
  const auto wrench = [&h](std::int64_t now) {
    h.engine.on_generic(now, WatchedTopic::kControlWrench,
                        {.timestamp_sample = static_cast<std::uint64_t>(now), .values = {9.0, 0, 0, 0}});
  };
  auto d = h.run(100);
  EXPECT_EQ(d.state, SafetyState::kWarning);
  EXPECT_NE(d.reason.find("controller heartbeat, estimator heartbeat, control/wrench"), std::string::npos) << d.reason;
  EXPECT_EQ(d.worst_rule, static_cast<std::uint8_t>(SafetyRule::kLiveness));
  EXPECT_EQ(d.cause, rule_bit(SafetyRule::kLiveness) | rule_bit(SafetyRule::kStaleData));
  // The stream and one heartbeat arrive: still waiting for the estimator.
  h.engine.on_heartbeat(h.t, beat(h.t, "controller"));
  d = h.run(2000, wrench);
  EXPECT_EQ(d.state, SafetyState::kWarning);
  EXPECT_NE(d.reason.find("starting: waiting for estimator heartbeat"), std::string::npos) << d.reason;
  EXPECT_EQ(d.reason.find("controller heartbeat"), std::string::npos) << d.reason;
  h.engine.on_heartbeat(h.t, beat(h.t, "estimator"));
  h.engine.on_heartbeat(h.t, beat(h.t, "controller"));
  d = h.run(10, wrench);
  EXPECT_EQ(d.state, SafetyState::kNominal) << d.reason;
  EXPECT_TRUE(d.reason.empty()) << d.reason;
}

// FAILSAFE for another rule while the start-up wait is on: that rule is the cause, and once it
// has cleared while the FAILSAFE is held for min_dwell_s the reason says so, not
// "FAILSAFE: starting: waiting for ..." (the wait is a WARNING's cause, never a FAILSAFE's).
TEST(RulesEngine, AStartupWaitIsNotListedAsTheCauseOfAFailsafe) {
  auto cfg = quiet_config();
  cfg.startup_grace_s = 8.0;
  cfg.min_dwell_s = 1.0;
  cfg.geofence.max_W = {3.0, 3.0, 3.0};
  cfg.geofence.common.clear_time_s = 0.0;
  cfg.liveness.components = {{"controller", 3.0}};
  Harness h(cfg);
  auto d = h.run(100, h.state([](StateSample& s) { s.q[0] = 10.0; }));
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_EQ(d.reason.rfind("FAILSAFE: ", 0), 0u) << d.reason;
  EXPECT_NE(d.reason.find("geofence"), std::string::npos) << d.reason;
  EXPECT_EQ(d.cause & rule_bit(SafetyRule::kLiveness), 0u) << "waiting is not a cause of the FAILSAFE";
  EXPECT_EQ(d.worst_rule, static_cast<std::uint8_t>(SafetyRule::kGeofence));
  EXPECT_NE(d.violated & rule_bit(SafetyRule::kLiveness), 0u);
  // Back inside the box; the FAILSAFE is held, and the wait is what holds now.
  d = h.run(10, h.state());
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_EQ(d.reason.rfind("FAILSAFE held for min_dwell_s (FAILSAFE: ", 0), 0u) << d.reason;
  EXPECT_NE(d.reason.find("now: starting: waiting for controller heartbeat"), std::string::npos) << d.reason;
}

// An estimator that has not converged at start-up (valid = false before its first fused pose
// and swing) is a start-up wait, a WARNING: every composed flight began with a 10-20 ms
// FAILSAFE for it before arming. Once it was valid, or after the grace, valid = false is the
// FAILSAFE it always was.
TEST(RulesEngine, AnEstimatorNotYetValidAtStartUpIsAWaitNotAFailsafe) {
  auto cfg = quiet_config();
  cfg.startup_grace_s = 2.0;
  cfg.min_dwell_s = 0.0;
  cfg.estimator.common.clear_time_s = 0.0;
  Harness h(cfg);
  const auto invalid = h.state([](StateSample& s) { s.valid = false; });
  auto d = h.run(50, invalid);
  EXPECT_EQ(d.state, SafetyState::kWarning) << d.reason;
  EXPECT_NE(d.reason.find("starting: waiting for a valid vehicle/state"), std::string::npos) << d.reason;
  EXPECT_EQ(d.worst_rule, static_cast<std::uint8_t>(SafetyRule::kEstimator));
  EXPECT_EQ(h.transitions_seen, 1) << "NOMINAL -> WARNING only";
  d = h.run(10, h.state());
  EXPECT_EQ(d.state, SafetyState::kNominal) << d.reason;
  d = h.run(10, invalid);
  EXPECT_EQ(d.state, SafetyState::kFailsafe) << "valid once: valid = false is a failure";
  EXPECT_NE(d.reason.find("estimator: vehicle/state valid = false"), std::string::npos) << d.reason;
  // Never valid: a FAILSAFE once the grace is over.
  Harness never(cfg);
  d = never.run(1500, never.state([](StateSample& s) { s.swing_valid = false; }));
  EXPECT_EQ(d.state, SafetyState::kWarning) << d.reason;
  d = never.run(1000, never.state([](StateSample& s) { s.swing_valid = false; }));
  EXPECT_EQ(d.state, SafetyState::kFailsafe) << d.reason;
  EXPECT_NE(d.reason.find("swing_valid = false"), std::string::npos) << d.reason;
}

TEST(RulesEngine, LivenessDdsWriterLost) {
  auto cfg = quiet_config();
  cfg.stale_data.vehicle_state_s = 10.0;  // watched, but the samples are not what fails here
  cfg.stale_data.check_sample_age = false;
  cfg.min_dwell_s = 0.0;
  cfg.liveness.common.clear_time_s = 0.0;
  Harness h(cfg);
  h.engine.on_reader_status(h.t, WatchedTopic::kVehicleState, {.deadline_missed_total = 0, .alive_writers = 0});
  h.run(100, h.state());
  EXPECT_EQ(h.last.state, SafetyState::kNominal) << "never had a writer: not lost";
  h.engine.on_reader_status(h.t, WatchedTopic::kVehicleState, {.deadline_missed_total = 0, .alive_writers = 1});
  h.run(100, h.state());
  EXPECT_EQ(h.last.state, SafetyState::kNominal);
  h.engine.on_reader_status(h.t, WatchedTopic::kVehicleState, {.deadline_missed_total = 0, .alive_writers = 0});
  auto d = h.run(10);
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_NE(d.reason.find("vehicle/state writer lost"), std::string::npos) << d.reason;
  h.engine.on_reader_status(h.t, WatchedTopic::kVehicleState, {.deadline_missed_total = 0, .alive_writers = 1});
  d = h.run(10, h.state());
  EXPECT_EQ(d.state, SafetyState::kNominal);
}

TEST(RulesEngine, EstimatorValidityFlags) {
  auto cfg = quiet_config();
  cfg.estimator.common.clear_time_s = 0.1;
  cfg.min_dwell_s = 0.0;
  Harness h(cfg);
  auto d = h.run(50, h.state([](StateSample& s) { s.valid = false; }));
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_NE(d.reason.find("valid = false"), std::string::npos);
  d = h.run(50, h.state());
  EXPECT_EQ(d.state, SafetyState::kFailsafe) << "clear_time_s 0.1 s";
  d = h.run(100, h.state());
  EXPECT_EQ(d.state, SafetyState::kNominal);
  d = h.run(50, h.state([](StateSample& s) { s.swing_valid = false; }));
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  h.run(200, h.state());
  cfg.estimator.require_swing_valid = false;
  Harness h2(cfg);
  d = h2.run(200, h2.state([](StateSample& s) { s.swing_valid = false; }));
  EXPECT_EQ(d.state, SafetyState::kNominal);
}

TEST(RulesEngine, NonFiniteSampleIsCountedIgnoredAndActivatesTheRule) {
  auto cfg = quiet_config();
  cfg.non_finite.common.clear_time_s = 0.5;
  cfg.min_dwell_s = 0.0;
  Harness h(cfg);
  h.run(100, h.state());
  // A NaN position far outside the fence would trip nothing but non_finite: it is not used.
  auto bad = hover(static_cast<std::uint64_t>(h.t + 10 * kMs));
  bad.q[0] = kNaN;
  h.engine.on_state(h.t + 10 * kMs, bad);
  auto d = h.run(10);
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_EQ(d.cause, rule_bit(SafetyRule::kNonFinite));
  EXPECT_EQ(d.non_finite_samples, 1u);
  EXPECT_EQ(h.engine.non_finite(WatchedTopic::kVehicleState), 1u);
  EXPECT_NE(d.reason.find("NaN/inf on vehicle/state"), std::string::npos) << d.reason;
  EXPECT_FALSE(h.engine.rule(SafetyRule::kGeofence).active);
  // Each topic's watched fields: inf on control/wrench, NaN on swing, setpoint, allocation, heartbeat, pose.
  h.engine.on_generic(h.t, WatchedTopic::kControlWrench,
                      {.timestamp_sample = 1, .values = {std::numeric_limits<double>::infinity()}});
  h.engine.on_swing(h.t, {.timestamp_sample = 1, .alpha_x = kNaN});
  h.engine.on_setpoint(h.t, {.timestamp_sample = 1, .p_WB = {0, kNaN, 0}});
  h.engine.on_allocation(h.t, {.timestamp_sample = 1, .unallocated = {0, 0, 0, kNaN}, .saturated = true});
  auto hb = beat(h.t, "controller");
  hb.numbers[1] = kNaN;
  h.engine.on_heartbeat(h.t, hb);
  PoseSample p;
  p.q_WB[2] = kNaN;
  h.engine.on_pose(h.t, p);
  d = h.run(10);
  EXPECT_EQ(d.non_finite_samples, 7u);
  EXPECT_NE(d.reason.find("(+5 topics)"), std::string::npos) << d.reason;
  // No further bad samples: released after clear_time_s.
  d = h.run(400, h.state());
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  d = h.run(200, h.state());
  EXPECT_EQ(d.state, SafetyState::kNominal);
  EXPECT_EQ(h.engine.rule(SafetyRule::kNonFinite).activations, 1u);
}

TEST(RulesEngine, PersistentSaturationWhileArmedIsAWarning) {
  auto cfg = quiet_config();
  cfg.saturation.limit_s = 0.5;
  cfg.saturation.common.clear_time_s = 0.2;
  cfg.min_dwell_s = 0.0;
  Harness h(cfg);
  const auto alloc = [&h](bool saturated) {
    return [&h, saturated](std::int64_t now) {
      h.engine.on_allocation(
          now,
          {.timestamp_sample = static_cast<std::uint64_t>(now), .unallocated = {0, 0, 0.1, 0}, .saturated = saturated});
    };
  };
  h.run(1000, alloc(true));
  EXPECT_EQ(h.last.state, SafetyState::kNominal) << "not armed";
  h.engine.on_mixer(h.t, {.timestamp_sample = 2, .state = 1});
  // Saturated, interrupted every 0.4 s: never 0.5 s without a break.
  for (int i = 0; i < 5; ++i) {
    h.run(400, alloc(true));
    h.run(10, alloc(false));
  }
  EXPECT_EQ(h.engine.rule(SafetyRule::kSaturation).activations, 0u);
  auto d = h.run(600, alloc(true));
  EXPECT_EQ(d.state, SafetyState::kWarning);
  EXPECT_GT(d.worst_value, 0.5);
  d = h.run(100, alloc(false));
  EXPECT_EQ(d.state, SafetyState::kWarning) << "clear_time_s 0.2 s";
  d = h.run(200, alloc(false));
  EXPECT_EQ(d.state, SafetyState::kNominal);
}

TEST(RulesEngine, MostSevereActiveRuleWins) {
  auto cfg = quiet_config();
  cfg.latch_kill = false;
  cfg.position_error.common.armed_only = false;
  cfg.position_error.common.trigger_time_s = 0.0;
  cfg.min_dwell_s = 0.0;
  for (auto* c : {&cfg.geofence.common, &cfg.tilt.common, &cfg.position_error.common}) c->clear_time_s = 0.0;
  Harness h(cfg);
  SetpointSample sp;
  sp.p_WB = {0, 0, 1};
  h.engine.on_setpoint(h.t, sp);
  // WARNING (position error 4 m) + FAILSAFE (geofence) + KILL (tilt): KILL.
  auto d = h.run(200, h.state([](StateSample& s) {
    s.q[0] = 4.0;
    s.q[3] = 80 * kDeg;
  }));
  EXPECT_EQ(d.state, SafetyState::kKill);
  const std::uint32_t all3 =
      rule_bit(SafetyRule::kGeofence) | rule_bit(SafetyRule::kTilt) | rule_bit(SafetyRule::kPositionError);
  EXPECT_EQ(d.violated, all3);
  EXPECT_EQ(d.cause, rule_bit(SafetyRule::kTilt));
  EXPECT_EQ(d.worst_rule, static_cast<std::uint8_t>(SafetyRule::kTilt));
  EXPECT_EQ(d.reason.rfind("KILL: tilt", 0), 0u) << d.reason;
  // Tilt recovers: FAILSAFE (geofence) remains; then WARNING; then NOMINAL.
  d = h.run(20, h.state([](StateSample& s) { s.q[0] = 4.0; }));
  EXPECT_EQ(d.state, SafetyState::kFailsafe);
  EXPECT_EQ(d.cause, rule_bit(SafetyRule::kGeofence));
  d = h.run(20, h.state([](StateSample& s) { s.q[0] = 2.0; }));
  EXPECT_EQ(d.state, SafetyState::kWarning);
  EXPECT_EQ(d.cause, rule_bit(SafetyRule::kPositionError));
  d = h.run(20, h.state());
  EXPECT_EQ(d.state, SafetyState::kNominal);
}

TEST(RulesEngine, MinimumDwellDelaysDeEscalationButNotEscalation) {
  auto cfg = quiet_config();
  cfg.min_dwell_s = 1.0;
  cfg.swing_angle.common.trigger_time_s = 0.0;
  cfg.swing_angle.common.clear_time_s = 0.0;
  cfg.tilt.common.trigger_time_s = 0.0;
  Harness h(cfg);
  h.run(20, h.state([](StateSample& s) { s.q[6] = 40 * kDeg; }));
  ASSERT_EQ(h.last.state, SafetyState::kFailsafe);
  const std::int64_t entered = h.t - 10 * kMs;
  h.run(500, h.state());  // the rule is released at once, the state is held
  EXPECT_FALSE(h.engine.rule(SafetyRule::kSwingAngle).active);
  EXPECT_EQ(h.last.state, SafetyState::kFailsafe);
  EXPECT_NE(h.last.reason.find("held for min_dwell_s"), std::string::npos) << h.last.reason;
  EXPECT_EQ(h.last.worst_rule, kNoRule);
  // Escalation during the dwell is immediate.
  auto d = h.run(10, h.state([](StateSample& s) { s.q[3] = 70 * kDeg; }));
  EXPECT_EQ(d.state, SafetyState::kKill);
  EXPECT_TRUE(d.transitioned);
  // Down to NOMINAL only 1 s after entering KILL.
  const std::int64_t kill_at = h.t;
  while (h.engine.state() != SafetyState::kNominal && h.t < kill_at + 3000 * kMs) h.run(10, h.state());
  EXPECT_EQ(h.engine.state(), SafetyState::kNominal);
  EXPECT_GE(h.t - kill_at, 1000 * kMs);
  EXPECT_LT(h.t - kill_at, 1000 * kMs + 200 * kMs);  // tilt clear_time 0.5 s < dwell 1 s
  EXPECT_GT(kill_at, entered);
}

TEST(RulesEngine, SeverityIsConfigurable) {
  auto cfg = quiet_config();
  cfg.swing_angle.common.severity = "kill";
  Harness h(cfg);
  EXPECT_EQ(h.run(200, h.state([](StateSample& s) { s.q[7] = 45 * kDeg; })).state, SafetyState::kKill);
  cfg.swing_angle.common.severity = "warning";
  Harness h2(cfg);
  EXPECT_EQ(h2.run(200, h2.state([](StateSample& s) { s.q[7] = 45 * kDeg; })).state, SafetyState::kWarning);
}

TEST(RulesEngine, DisabledRuleNeverActivates) {
  auto cfg = quiet_config();
  cfg.tilt.common.enabled = false;
  Harness h(cfg);
  EXPECT_EQ(h.run(500, h.state([](StateSample& s) { s.q[3] = 80 * kDeg; })).state, SafetyState::kNominal);
}

TEST(RulesEngine, InconsistentConfigIsRefused) {
  auto cfg = quiet_config();
  cfg.tilt.clear_deg = 70.0;
  EXPECT_THROW(RulesEngine{cfg}, std::invalid_argument);
  try {
    check(cfg, "f.yaml");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "f.yaml: key 'tilt.clear_deg': value '70': expected less than tilt.limit_deg (60)");
  }
  auto c2 = quiet_config();
  c2.geofence.min_W[2] = 5.0;
  EXPECT_THROW(check(c2, "f"), config::ConfigError);
  auto c3 = quiet_config();
  c3.liveness.components = {{"mixer", 1.0}, {"mixer", 2.0}};
  EXPECT_THROW(check(c3, "f"), config::ConfigError);
}

TEST(RulesEngine, DefaultsPassTheSchema) {
  SafetyConfig c;
  EXPECT_NO_THROW(config::validate(c, "<defaults>"));
  EXPECT_NO_THROW(check(c, "<defaults>"));
}

}  // namespace
}  // namespace antiswing::safety
