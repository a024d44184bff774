// Functional tests of the simulator's PWM rotor input: the mixer's pulses, read back through
// the ESC curve, are the mixer's rotor speeds; a stop pulse or a disabled channel stops a
// rotor; the node flies on the PWM input instead of actuators/motors.
#include "pwm_rotor_input.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "antiswing/bus/fake_bus.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/pwm/memory_pwm.hpp"
#include "simulator_node.hpp"

namespace antiswing::sim {
namespace {

namespace fs = std::filesystem;

TEST(PwmRotorInput, PulsesBecomeRotorSpeedsThroughTheCurve) {
  pwm::EscCurve esc;  // 1000..2000 us, disarmed 900 us, a = 0.3
  const double omega_max = 900.0;
  pwm::MemoryPwm port;
  PwmRotorInput in(port, esc, omega_max);
  EXPECT_FALSE(in.read(0));  // not started
  EXPECT_EQ(in.failures(), 1u);
  port.start(2'500'000, 900'000);
  auto m = in.read(5);
  ASSERT_TRUE(m);
  EXPECT_FALSE(m->armed());
  for (double w : m->omega()) EXPECT_EQ(w, 0.0);
  // omega = 600 rad/s -> T = (600/900)^2; the mixer's pulse for it reads back as 600 rad/s.
  const double t = (600.0 / 900.0) * (600.0 / 900.0);
  const auto duty = static_cast<std::uint64_t>(std::llround(pwm::pulse_us(esc, t) * 1e3));
  port.write({duty, duty, 1'000'000, 900'000});
  m = in.read(10);
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->armed());
  EXPECT_NEAR(m->omega()[0], 600.0, 0.5);  // 1 ns of duty resolution
  EXPECT_NEAR(m->omega()[1], 600.0, 0.5);
  EXPECT_EQ(m->omega()[2], 0.0);  // 1000 us: zero thrust
  EXPECT_EQ(m->omega()[3], 0.0);  // stop pulse
  EXPECT_EQ(m->timestamp_sample(), 10u);
  pwm::PwmFrame f = *port.read();
  f[0].enabled = false;
  EXPECT_EQ(motor_command_from_pwm(f, esc, omega_max, 0).omega()[0], 0.0);
}

TEST(PwmRotorInput, TheSimulatorNodeFliesOnThePwmInput) {
  const fs::path root(ANTISWING_SOURCE_DIR);
  const auto scenario = config::load_file<Scenario>(root / "config/scenarios/hover_push_wind.yaml");
  const auto params = config::load_file<VehicleParams>(root / "config/vehicle/q450.yaml");
  SimulatorConfig cfg;
  cfg.natnet.enabled = false;
  bus::FakeBus bus;
  SimulatorNode node(bus, cfg, params, scenario, nullptr);
  pwm::MemoryPwm port;
  port.start(2'500'000, 900'000);
  PwmRotorInput in(port, params.esc, params.omega_max);
  node.set_rotor_input(&in);
  // An armed command on the topic is ignored: the plant stays held.
  msg::MotorCommand m;
  m.omega({600.0, 600.0, 600.0, 600.0});
  m.armed(true);
  bus.inject(bus::topics::kMotors, m);
  node.step(0);
  node.step(4'000'000);
  EXPECT_TRUE(node.holding());
  // Hover pulses on the PWM port: the plant runs, its rotors go to the pulses' speed.
  const Vector4d hover = hover_rotor_speeds(params, true);
  const double t = (hover(0) / params.omega_max) * (hover(0) / params.omega_max);
  const auto duty = static_cast<std::uint64_t>(std::llround(pwm::pulse_us(params.esc, t) * 1e3));
  port.write({duty, duty, duty, duty});
  for (std::int64_t k = 2; k < 100; ++k) node.step(k * 4'000'000);
  EXPECT_FALSE(node.holding());
  EXPECT_NEAR(node.simulation().plant().rotor_speeds()(0), hover(0), 2.0);
}

}  // namespace
}  // namespace antiswing::sim
