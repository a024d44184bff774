// Functional tests of MixerNode on the FakeBus with an in-memory PWM port: arming on command,
// refusals on actuators/status, rejected wrenches never reach a motor, command timeout and
// silent monitor into the descent profile, safety KILL, the allocation status, the PWM pulses.
#include "antiswing/mixer_node/mixer_node.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "antiswing/bus/fake_bus.hpp"
#include "antiswing/config/doc_writer.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/pwm/memory_pwm.hpp"

namespace antiswing::mixer_node {
namespace {

namespace fs = std::filesystem;
namespace topics = bus::topics;
using mixer::ArmingState;

constexpr std::int64_t kMs = 1'000'000;  // ns
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

MixerVehicle q450() { return load_vehicle((fs::path(ANTISWING_SOURCE_DIR) / "config/vehicle/q450.yaml").string()); }

msg::ControlWrench wrench(double u1, double tx = 0.0, double ty = 0.0, double tz = 0.0, std::uint64_t ts = 1) {
  msg::ControlWrench w;
  w.timestamp_sample(ts);
  w.timestamp(ts);
  w.u1(u1);
  w.tau_B({tx, ty, tz});
  return w;
}

msg::SafetyStatus safety(std::uint8_t st) {
  msg::SafetyStatus s;
  s.state(st);
  return s;
}

msg::ArmingCommand command(std::uint8_t kind) {
  msg::ArmingCommand c;
  c.kind(kind);
  bus::set_text(c.source(), "test");
  return c;
}

/// Collective thrust of a motor command, N (sum C_T omega^2).
double thrust_of(const msg::MotorCommand& m, const MixerVehicle& v) {
  double f = 0.0;
  for (double w : m.omega()) f += v.mixer.geometry.thrust_coeff * w * w;
  return f;
}

class Node : public ::testing::Test {
 protected:
  void make(const MixerNodeConfig& c = {}) {
    cfg = c;
    node = std::make_unique<MixerNode>(bus, cfg, vehicle, &pwm);
  }
  /// Safety NOMINAL + a hover wrench, then ARM, at t.
  void arm(std::int64_t t) {
    bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_NOMINAL));
    bus.inject(topics::kControlWrench, wrench(vehicle.hover_thrust_n));
    bus.inject(topics::kArming, command(msg::ARM_ARM));
    node->step(t);
    ASSERT_EQ(node->state(), ArmingState::kArmed) << node->arming().last_reason();
  }
  msg::MotorCommand motors() const { return *bus.last_published(topics::kMotors); }
  msg::MixerStatus status() const { return *bus.last_published(topics::kMixerStatus); }

  bus::FakeBus bus;
  MixerVehicle vehicle = q450();
  pwm::MemoryPwm pwm;
  MixerNodeConfig cfg;
  std::unique_ptr<MixerNode> node;
};

TEST_F(Node, DisarmedStopsTheRotorsAndPublishesItsState) {
  make();
  node->step(0);
  EXPECT_FALSE(motors().armed());
  for (double w : motors().omega()) EXPECT_EQ(w, 0.0);
  EXPECT_EQ(status().state(), msg::MIXER_DISARMED);
  EXPECT_FALSE(bus.last_published(topics::kAllocation));  // nothing mixed
  // output dds: the PWM port is not touched.
  EXPECT_FALSE(pwm.read());
}

TEST_F(Node, ArmsOnCommandAndMixesTheWrenchExactly) {
  make();
  node->step(0);
  arm(10 * kMs);
  const auto m = motors();
  EXPECT_TRUE(m.armed());
  EXPECT_NEAR(thrust_of(m, vehicle), vehicle.hover_thrust_n, 1e-9);
  const auto st = status();
  EXPECT_EQ(st.state(), msg::MIXER_ARMED);
  EXPECT_EQ(st.previous_state(), msg::MIXER_DISARMED);
  EXPECT_EQ(st.transitions(), 1u);
  EXPECT_EQ(bus::get_text(st.reason()), "ARM command");
  EXPECT_EQ(st.timestamp_sample(), static_cast<std::uint64_t>(10 * kMs));
  const auto a = *bus.last_published(topics::kAllocation);
  EXPECT_FALSE(a.saturated());
  for (auto l : a.limit()) EXPECT_EQ(l, msg::ALLOC_FREE);
  // Disarm on command.
  bus.inject(topics::kArming, command(msg::ARM_DISARM));
  node->step(20 * kMs);
  EXPECT_EQ(node->state(), ArmingState::kDisarmed);
  EXPECT_FALSE(motors().armed());
}

TEST_F(Node, EveryRefusalIsPublishedWithItsReason) {
  make();
  bus.inject(topics::kControlWrench, wrench(10.0));
  bus.inject(topics::kArming, command(msg::ARM_ARM));  // no safety/status yet
  node->step(0);
  EXPECT_EQ(node->state(), ArmingState::kDisarmed);
  EXPECT_EQ(status().refusals(), 1u);
  EXPECT_EQ(bus::get_text(status().reason()), "ARM refused: no safety/status received");
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_WARNING));
  bus.inject(topics::kArming, command(msg::ARM_ARM));
  node->step(1 * kMs);
  EXPECT_EQ(status().refusals(), 2u);
  EXPECT_EQ(bus::get_text(status().reason()), "ARM refused: safety state WARNING");
  bus.inject(topics::kArming, command(msg::ARM_RESET));
  node->step(2 * kMs);
  EXPECT_EQ(status().refusals(), 3u);
  EXPECT_FALSE(motors().armed());
}

TEST_F(Node, NonFiniteAndImplausibleWrenchesAreRejectedAndNeverReachAMotor) {
  make();
  arm(0);
  const auto before = motors().omega();
  const std::vector<msg::ControlWrench> bad{wrench(kNaN), wrench(10.0, kNaN), wrench(1e300), wrench(10.0, 0, 0, -50.0),
                                            wrench(std::numeric_limits<double>::infinity())};
  std::int64_t t = 0;
  for (const auto& w : bad) {
    t += 1 * kMs;
    bus.inject(topics::kControlWrench, w);
    node->step(t);
    EXPECT_EQ(node->state(), ArmingState::kArmed);
    EXPECT_EQ(motors().omega(), before);  // the last valid wrench, not the bad one
    for (double o : motors().omega()) EXPECT_TRUE(std::isfinite(o));
  }
  EXPECT_EQ(node->stats().rejected_wrenches, bad.size());
  // Rejected wrenches do not count as fresh: only bad ones for 0.1 s -> FAILSAFE.
  for (t = 10 * kMs; t <= 120 * kMs; t += 10 * kMs) {
    bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_NOMINAL));
    bus.inject(topics::kControlWrench, wrench(kNaN));
    node->step(t);
  }
  EXPECT_EQ(node->state(), ArmingState::kFailsafe);
}

TEST_F(Node, CommandTimeoutRunsTheDescentProfileThenDisarms) {
  make();
  arm(0);
  std::int64_t t = 0;
  for (; node->state() == ArmingState::kArmed && t < 1000 * kMs; t += 4 * kMs) {
    bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_NOMINAL));
    node->step(t);
  }
  ASSERT_EQ(node->state(), ArmingState::kFailsafe);
  EXPECT_GT(t, 100 * kMs);
  EXPECT_LE(t, 112 * kMs);  // within a tick of the 0.1 s timeout
  EXPECT_NE(bus::get_text(status().reason()).find("command timeout"), std::string::npos);
  const std::int64_t t_fs = node->arming().entered_ns();
  // Hold: 0.95 of hover, zero torques (no fresh wrench).
  node->step(t_fs + 1000 * kMs);
  EXPECT_NEAR(thrust_of(motors(), vehicle), 0.95 * vehicle.hover_thrust_n, 1e-6);
  EXPECT_TRUE(motors().armed());
  const auto o = motors().omega();
  EXPECT_NEAR(o[0], o[1], 1e-9);
  EXPECT_NEAR(o[0], o[2], 1e-9);
  // Ramp: halfway.
  node->step(t_fs + 2500 * kMs);
  EXPECT_NEAR(thrust_of(motors(), vehicle), 0.5 * 0.95 * vehicle.hover_thrust_n, 1e-6);
  // End: rotors stop, DISARMED.
  node->step(t_fs + 3000 * kMs);
  EXPECT_EQ(node->state(), ArmingState::kDisarmed);
  EXPECT_FALSE(motors().armed());
  EXPECT_EQ(bus::get_text(status().reason()), "failsafe descent complete");
}

TEST_F(Node, SilentMonitorIsFailsafeKeepingTheControllersTorques) {
  make();
  arm(0);
  std::int64_t t = 0;
  for (; node->state() == ArmingState::kArmed && t < 2000 * kMs; t += 4 * kMs) {
    bus.inject(topics::kControlWrench, wrench(vehicle.hover_thrust_n, 0.05, 0.0, 0.0));
    node->step(t);
  }
  ASSERT_EQ(node->state(), ArmingState::kFailsafe);
  EXPECT_GT(t, 500 * kMs);
  EXPECT_LE(t, 512 * kMs);
  EXPECT_NE(bus::get_text(status().reason()).find("safety monitor silent"), std::string::npos);
  // The controller is alive: its roll torque is kept, the collective is the profile's.
  bus.inject(topics::kControlWrench, wrench(vehicle.hover_thrust_n + 5.0, 0.05, 0.0, 0.0));
  node->step(t + 4 * kMs);
  const auto& b = node->mixer().effectiveness();
  const auto o = motors().omega();
  Vector4d s(o[0] * o[0], o[1] * o[1], o[2] * o[2], o[3] * o[3]);
  const Vector4d w = b * s;
  EXPECT_NEAR(w(0), 0.95 * vehicle.hover_thrust_n, 1e-6);
  EXPECT_NEAR(w(1), 0.05, 1e-9);
}

TEST_F(Node, MonitorNotRequiredMeansSilenceIsNoFailsafe) {
  MixerNodeConfig c;
  c.require_safety_monitor = false;
  make(c);
  bus.inject(topics::kControlWrench, wrench(vehicle.hover_thrust_n));
  bus.inject(topics::kArming, command(msg::ARM_ARM));
  node->step(0);
  ASSERT_EQ(node->state(), ArmingState::kArmed);
  for (std::int64_t t = 4 * kMs; t < 2000 * kMs; t += 4 * kMs) {
    bus.inject(topics::kControlWrench, wrench(vehicle.hover_thrust_n));
    node->step(t);
  }
  EXPECT_EQ(node->state(), ArmingState::kArmed);
}

TEST_F(Node, SafetyKillStopsTheRotorsUntilReset) {
  make();
  arm(0);
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_KILL));
  bus.inject(topics::kControlWrench, wrench(vehicle.hover_thrust_n));
  node->step(4 * kMs);
  EXPECT_EQ(node->state(), ArmingState::kKilled);
  EXPECT_FALSE(motors().armed());
  for (double w : motors().omega()) EXPECT_EQ(w, 0.0);
  EXPECT_EQ(status().state(), msg::MIXER_KILLED);
  EXPECT_EQ(bus::get_text(status().reason()), "safety/status KILL");
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_NOMINAL));
  bus.inject(topics::kArming, command(msg::ARM_ARM));
  node->step(8 * kMs);
  EXPECT_EQ(node->state(), ArmingState::kKilled);
  bus.inject(topics::kArming, command(msg::ARM_RESET));
  node->step(12 * kMs);
  EXPECT_EQ(node->state(), ArmingState::kDisarmed);
}

TEST_F(Node, SafetyFailsafeIsFailsafe) {
  make();
  arm(0);
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_FAILSAFE));
  bus.inject(topics::kControlWrench, wrench(vehicle.hover_thrust_n));
  node->step(4 * kMs);
  EXPECT_EQ(node->state(), ArmingState::kFailsafe);
  EXPECT_TRUE(motors().armed());
}

TEST_F(Node, AllocationStatusIsSignedPerAxis) {
  make();
  arm(0);
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_NOMINAL));
  bus.inject(topics::kControlWrench, wrench(vehicle.hover_thrust_n, 0.0, 0.0, -2.0));  // yaw far beyond authority
  node->step(4 * kMs);
  const auto a = *bus.last_published(topics::kAllocation);
  EXPECT_TRUE(a.saturated());
  EXPECT_EQ(a.limit()[2], msg::ALLOC_LOWER);
  EXPECT_EQ(a.limit()[0], msg::ALLOC_FREE);
  EXPECT_EQ(a.limit()[3], msg::ALLOC_FREE);
  EXPECT_LT(a.unallocated()[2], 0.0);
  EXPECT_EQ(a.unallocated()[0], 0.0);
  bus.inject(topics::kControlWrench, wrench(90.0));  // above max thrust
  node->step(8 * kMs);
  const auto b = *bus.last_published(topics::kAllocation);
  EXPECT_EQ(b.limit()[3], msg::ALLOC_UPPER);
  EXPECT_NEAR(b.unallocated()[3], 90.0 - node->mixer().max_thrust(), 1e-9);
}

TEST_F(Node, PwmOutputCarriesTheCurveAndTheDisarmedPulse) {
  MixerNodeConfig c;
  c.output = "pwm";
  make(c);
  const auto started = pwm.read();  // started in the constructor
  ASSERT_TRUE(started);
  for (const auto& ch : *started) {
    EXPECT_EQ(ch.period_ns, 2'500'000u);
    EXPECT_EQ(ch.duty_ns, 900'000u);
    EXPECT_TRUE(ch.enabled);
  }
  node->step(0);
  EXPECT_FALSE(bus.last_published(topics::kMotors));  // output pwm only: nothing on DDS
  for (const auto& ch : pwm.frame()) EXPECT_EQ(ch.duty_ns, 900'000u);
  arm(4 * kMs);
  // Hover: each rotor at T = (omega/omega_max)^2 of the hover speed; pulse from the curve.
  const double omega_h = std::sqrt(vehicle.hover_thrust_n / (4.0 * vehicle.mixer.geometry.thrust_coeff));
  const double t_h = (omega_h / vehicle.mixer.omega_max) * (omega_h / vehicle.mixer.omega_max);
  const double a = vehicle.esc.thrust_model_factor;
  const double u = (-(1.0 - a) + std::sqrt((1.0 - a) * (1.0 - a) + 4.0 * a * t_h)) / (2.0 * a);
  for (const auto& ch : pwm.frame()) EXPECT_NEAR(static_cast<double>(ch.duty_ns), (1000.0 + 1000.0 * u) * 1e3, 1.0);
  node->stop(8 * kMs);
  for (const auto& ch : pwm.frame()) EXPECT_EQ(ch.duty_ns, 900'000u);
}

TEST_F(Node, BothOutputsWriteDdsAndPwm) {
  MixerNodeConfig c;
  c.output = "both";
  make(c);
  arm(0);
  EXPECT_TRUE(motors().armed());
  EXPECT_GT(pwm.frame()[0].duty_ns, 1'000'000u);
}

TEST_F(Node, HeartbeatCountsRejectedWrenches) {
  make();
  bus.inject(topics::kControlWrench, wrench(kNaN));
  node->step(0);
  const auto hb = *bus.last_published(topics::kComponentStatus);
  EXPECT_EQ(bus::get_text(hb.name()), "mixer");
  EXPECT_EQ(hb.rejected_inputs(), 1u);
}

// ---- config ------------------------------------------------------------------------------

TEST(MixerConfig, ShippedConfigLoadsAndItsVehicleResolves) {
  const fs::path file = fs::path(ANTISWING_SOURCE_DIR) / "config/mixer.yaml";
  const auto cfg = config::load_file<MixerNodeConfig>(file);
  EXPECT_EQ(cfg.output, "dds");
  const std::string v = resolve_vehicle_file(cfg.vehicle_file, file.string(), "");
  EXPECT_TRUE(fs::equivalent(v, fs::path(ANTISWING_SOURCE_DIR) / "config/vehicle/q450.yaml"));
  const auto veh = load_vehicle(v);
  EXPECT_NEAR(veh.hover_thrust_n, 1.7 * 9.81, 1e-9);
  EXPECT_EQ(veh.esc.pwm_disarmed_us, 900.0);
  EXPECT_NO_THROW(check_config(cfg, veh, file.string()));
}

TEST(MixerConfig, CrossKeyChecks) {
  MixerNodeConfig cfg;
  cfg.output = "pwm";
  cfg.pwm_period_us = 1500.0;
  EXPECT_THROW(check_config(cfg, q450(), "x"), config::ConfigError);
  cfg.pwm_period_us = 2500.0;
  cfg.pwm.channels = {0.0, 0.0, 1.0, 2.0};
  EXPECT_THROW(check_config(cfg, q450(), "x"), config::ConfigError);
  EXPECT_THROW(resolve_vehicle_file("nope.yaml", "", ""), config::ConfigError);
}

TEST(MixerConfig, DocsCarryTheCurrentKeyTable) {
  std::ostringstream table;
  config::write_markdown<MixerNodeConfig>(table);
  std::ifstream in(fs::path(ANTISWING_SOURCE_DIR) / "docs/mixer.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(doc.find(table.str()), std::string::npos)
      << "docs/mixer.md lacks the key table of write_markdown<MixerNodeConfig>:\n"
      << table.str();
}

}  // namespace
}  // namespace antiswing::mixer_node
