#include "antiswing/simulator/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/math/rotation.hpp"
#include "hover_hold.hpp"
#include "test_paths.hpp"

namespace antiswing::sim {
namespace {

using testing::HoverHold;
using testing::repo_file;

Scenario short_scenario() {
  Scenario s;
  s.duration = 3.0;
  TimelineEvent wind;
  wind.kind = EventKind::kWind;
  wind.wind = {0.0, 2.0, 0.0};
  wind.turbulence_std = 0.5;
  TimelineEvent push;
  push.kind = EventKind::kPush;
  push.t = 1.0;
  push.duration = 0.2;
  push.force = {1.0, 0.5, 0.0};
  s.events = {wind, push};
  return s;
}

struct Trace {
  std::vector<Vector8d> q;
  std::vector<Vector3d> mocap;
  std::vector<Vector3d> gyro;
  std::vector<int> pot;
};

Trace run(const Scenario& s, std::uint64_t seed) {
  const VehicleParams p;
  Simulation sim(p, s, seed);
  HoverHold hold(p);
  Trace t;
  while (!sim.done()) {
    sim.step(hold.command(sim.plant(), s.target().p_WB));
    t.q.push_back(sim.truth().q);
    if (sim.mocap() && sim.mocap()->tracking_valid) t.mocap.push_back(sim.mocap()->p_WB);
    if (sim.imu()) t.gyro.push_back(sim.imu()->gyro_B);
    if (sim.swing()) t.pot.push_back(sim.swing()->counts[0]);
  }
  return t;
}

TEST(Simulation, SameSeedSameTrajectoryDifferentSeedDifferent) {
  const Scenario s = short_scenario();
  const Trace a = run(s, 7), b = run(s, 7), c = run(s, 8);
  ASSERT_EQ(a.q.size(), 3000u);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.mocap, b.mocap);
  EXPECT_EQ(a.gyro, b.gyro);
  EXPECT_EQ(a.pot, b.pot);
  EXPECT_NE(a.q.back(), c.q.back());  // turbulence differs
  EXPECT_NE(a.gyro, c.gyro);
}

TEST(Simulation, TimeAdvancesByFixedStepAndStops) {
  Scenario s;
  s.duration = 0.5;
  s.sim_rate_hz = 800.0;
  const VehicleParams p;
  Simulation sim(p, s, 1);
  EXPECT_DOUBLE_EQ(sim.dt(), 1.0 / 800.0);
  int n = 0;
  while (!sim.done()) {
    sim.step(hover_rotor_speeds(p, true));
    ++n;
  }
  EXPECT_EQ(n, 400);
  EXPECT_NEAR(sim.time(), 0.5, 1e-12);
  sim.reset();
  EXPECT_EQ(sim.time(), 0.0);
  EXPECT_FALSE(sim.done());
}

TEST(Simulation, ClaspAndUnclaspEventsSwitchThePlantOnTime) {
  Scenario s;
  s.duration = 4.0;
  s.payload_attached = false;
  TimelineEvent c;
  c.kind = EventKind::kClasp;
  c.t = 1.0;
  TimelineEvent u;
  u.kind = EventKind::kUnclasp;
  u.t = 2.5;
  s.events = {u, c};
  const VehicleParams p;
  Simulation sim(p, s, 1);
  HoverHold hold(p);
  bool seen_attached = false;
  while (!sim.done()) {
    const double t0 = sim.time();
    sim.step(hold.command(sim.plant(), Vector3d(0.0, 0.0, 1.0)));
    const bool expect = t0 >= 1.0 - 1e-9 && t0 < 2.5 - 1e-9;
    ASSERT_EQ(sim.plant().payload_attached(), expect) << "t " << t0;
    seen_attached |= expect;
    ASSERT_TRUE(sim.truth().q.allFinite());
  }
  EXPECT_TRUE(seen_attached);
  // The hold brought the vehicle back near its set-point after both switches.
  EXPECT_LT((sim.truth().q.head<3>() - Vector3d(0.0, 0.0, 1.0)).norm(), 0.1);
}

TEST(Simulation, SensorSamplesCarrySampleAndDeliveryTimes) {
  Scenario s;
  s.duration = 1.0;
  const VehicleParams p;
  Simulation sim(p, s, 3);
  int mocap = 0, imu = 0, swing = 0;
  while (!sim.done()) {
    sim.step(hover_rotor_speeds(p, true));
    if (sim.mocap()) {
      ++mocap;
      EXPECT_NEAR(sim.mocap()->t_delivery, sim.time(), 1e-12);
      EXPECT_GE(sim.mocap()->t_delivery - sim.mocap()->t_sample, s.sensors.mocap.latency - 1e-9);
    }
    imu += sim.imu().has_value();
    swing += sim.swing().has_value();
  }
  // Latency shifts the first deliveries: about rate * (duration - latency) samples.
  EXPECT_NEAR(mocap, 120 * (1.0 - s.sensors.mocap.latency), 2);
  EXPECT_NEAR(imu, 500 * (1.0 - s.sensors.imu.latency), 2);
  EXPECT_NEAR(swing, 200 * (1.0 - s.sensors.swing.latency), 2);
}

TEST(Simulation, HeldStepsAdvanceSensorsButNotThePlantOrTheTimeline) {
  Scenario s;
  s.duration = 3.0;
  TimelineEvent push;
  push.kind = EventKind::kPush;
  push.t = 0.5;
  push.duration = 0.1;
  push.force = {1.0, 0.0, 0.0};
  s.events = {push};
  const VehicleParams p;
  Simulation sim(p, s, 3);
  const State8 initial = sim.truth();
  int imu = 0;
  std::optional<ImuSample> last_imu;
  for (int k = 0; k < 1000; ++k) {  // 1 s on the stand
    sim.step_held();
    imu += sim.imu().has_value();
    if (sim.imu()) last_imu = sim.imu();
    ASSERT_EQ(sim.disturbance().f_payload_W, Vector3d::Zero());
  }
  EXPECT_NEAR(sim.time(), 1.0, 1e-12);
  EXPECT_EQ(sim.scenario_time(), 0.0);
  EXPECT_EQ(sim.truth().q, initial.q);
  EXPECT_NEAR(imu, 500, 2);
  ASSERT_TRUE(last_imu);
  EXPECT_NEAR(last_imu->accel_B.z(), math::kGravity, 0.3);  // at rest on the stand
  // Released: the push comes 0.5 s of scenario time later, not at once.
  bool pushed_early = false, pushed = false;
  for (int k = 0; k < 700; ++k) {
    sim.step(hover_rotor_speeds(p, true));
    const bool on = sim.disturbance().f_payload_W.x() > 0.0;
    if (on && sim.scenario_time() < 0.5) pushed_early = true;
    pushed |= on;
  }
  EXPECT_FALSE(pushed_early);
  EXPECT_TRUE(pushed);
  EXPECT_NEAR(sim.time(), 1.7, 1e-12);
}

TEST(Simulation, RejectsSensorFasterThanSimulation) {
  Scenario s;
  s.sim_rate_hz = 400.0;  // IMU default 500 Hz
  EXPECT_THROW(Simulation(VehicleParams{}, s, 1), std::invalid_argument);
}

/// Peak swing (deg) of hover_push_wind under the plain PD hold (no swing feedback).
/// The push of the scenario file was tuned with this measurement.
TEST(Simulation, HoverPushWindPushGivesThesisSizedSwing) {
  const auto s = config::load_file<Scenario>(repo_file("config/scenarios/hover_push_wind.yaml"));
  const auto p = config::load_file<VehicleParams>(repo_file(s.vehicle));
  Simulation sim(p, s, s.seed);
  HoverHold hold(p);
  double peak_before = 0.0, peak = 0.0, peak_x = 0.0, peak_y = 0.0, t_peak = 0.0;
  double min_tension = 1e9;
  while (!sim.done()) {
    sim.step(hold.command(sim.plant(), s.target().p_WB));
    const auto& q = sim.truth().q;
    const double swing = std::hypot(q[idx::kAlphaX], q[idx::kAlphaY]) * math::kRadToDeg;
    if (sim.time() < 2.0) {
      peak_before = std::max(peak_before, swing);
    } else {
      if (swing > peak) t_peak = sim.time();
      peak = std::max(peak, swing);
      peak_x = std::max(peak_x, std::abs(q[idx::kAlphaX]) * math::kRadToDeg);
      peak_y = std::max(peak_y, std::abs(q[idx::kAlphaY]) * math::kRadToDeg);
    }
    min_tension = std::min(min_tension, sim.plant().cable_tension());
    ASSERT_FALSE(sim.last_report().cable_slack);
  }
  std::printf(
      "hover_push_wind: peak swing before push %.2f deg, after push %.2f deg at t = %.2f s "
      "(|alpha_x| %.2f, |alpha_y| %.2f deg), min tension %.3f N\n",
      peak_before, peak, t_peak, peak_x, peak_y, min_tension);
  EXPECT_LT(peak_before, 5.0);  // wind alone
  EXPECT_GE(peak, 25.0);
  EXPECT_LE(peak, 30.0);
}

TEST(Simulation, CommandLatencyDelaysTheRotorCommands) {
  Scenario s;
  s.duration = 0.1;
  Scenario late = s;
  late.command_latency = 0.010;  // 10 steps at 1 kHz
  const VehicleParams p;
  Simulation a(p, s, 1), b(p, late, 1);
  const Vector4d hover = hover_rotor_speeds(p, true);
  const Vector4d high = hover + Vector4d::Constant(100.0);
  std::vector<Vector4d> ra, rb;
  for (int k = 0; k < 60; ++k) {
    const Vector4d cmd = k >= 5 ? high : hover;
    a.step(cmd);
    b.step(cmd);
    ra.push_back(a.plant().rotor_speeds());
    rb.push_back(b.plant().rotor_speeds());
  }
  // b's rotors follow a's exactly 10 steps later (a command at step k reaches b at k + 10).
  for (int k = 0; k < 15; ++k) EXPECT_NEAR(rb[static_cast<std::size_t>(k)].norm(), ra[0].norm(), 1e-9) << k;
  for (int k = 15; k < 60; ++k)
    EXPECT_NEAR((rb[static_cast<std::size_t>(k)] - ra[static_cast<std::size_t>(k - 10)]).norm(), 0.0, 1e-9) << k;
}

}  // namespace
}  // namespace antiswing::sim
