// Unit tests of the PWM port: the thrust-to-pulse curve, the sysfs output written to a
// temporary tree, the sysfs input reading it back, the in-memory port.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "antiswing/pwm/esc_curve.hpp"
#include "antiswing/pwm/memory_pwm.hpp"
#include "antiswing/pwm/sysfs_pwm.hpp"

namespace antiswing::pwm {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

TEST(EscCurve, EndpointsAndHandComputedMidpoint) {
  EscCurve c;  // 1000..2000 us, a = 0.3
  EXPECT_DOUBLE_EQ(pulse_us(c, 0.0), 1000.0);
  EXPECT_DOUBLE_EQ(pulse_us(c, 1.0), 2000.0);
  // T = 0.3 u^2 + 0.7 u at u = 0.5: 0.075 + 0.35 = 0.425 -> 1500 us.
  EXPECT_NEAR(pulse_us(c, 0.425), 1500.0, 1e-9);
  EXPECT_NEAR(thrust_fraction(c, 1500.0), 0.425, 1e-12);
  c.thrust_model_factor = 0.0;  // linear
  EXPECT_NEAR(pulse_us(c, 0.25), 1250.0, 1e-12);
  c.thrust_model_factor = 1.0;  // quadratic: u = sqrt(T)
  EXPECT_NEAR(pulse_us(c, 0.25), 1500.0, 1e-9);
}

TEST(EscCurve, RoundTripAndClamping) {
  EscCurve c;
  for (double t = 0.0; t <= 1.0; t += 0.05) EXPECT_NEAR(thrust_fraction(c, pulse_us(c, t)), t, 1e-12);
  EXPECT_DOUBLE_EQ(pulse_us(c, -1.0), 1000.0);
  EXPECT_DOUBLE_EQ(pulse_us(c, 7.0), 2000.0);
  EXPECT_DOUBLE_EQ(pulse_us(c, std::nan("")), 900.0);
  EXPECT_TRUE(is_stop_pulse(c, 900.0));
  EXPECT_TRUE(is_stop_pulse(c, 0.0));
  EXPECT_FALSE(is_stop_pulse(c, 1000.0));
  EXPECT_NO_THROW(c.check());
  c.pwm_disarmed_us = 1000.0;
  EXPECT_THROW(c.check(), std::invalid_argument);
}

class SysfsTree : public ::testing::Test {
 protected:
  void SetUp() override {
    root = fs::path(::testing::TempDir()) / ("antiswing_pwm_" + std::to_string(::getpid()) + "_" +
                                             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root);
    fs::create_directories(root / "pwmchip2");
    cfg.root = root.string();
    cfg.chip = 2;
    cfg.channels = {4.0, 5.0, 6.0, 7.0};
  }
  void TearDown() override { fs::remove_all(root); }
  fs::path root;
  SysfsPwmConfig cfg;
};

TEST_F(SysfsTree, StartExportsAndWritesPeriodDisarmedDutyAndEnable) {
  cfg.create_dirs = true;  // a plain directory does not create pwmM on export
  SysfsPwmOutput out(cfg);
  out.start(2'500'000, 900'000);
  const fs::path chip = root / "pwmchip2";
  EXPECT_EQ(slurp(chip / "export"), "7\n");  // the last channel exported (each write replaces the file)
  for (int m = 4; m < 8; ++m) {
    const fs::path d = chip / ("pwm" + std::to_string(m));
    ASSERT_TRUE(fs::is_directory(d));
    EXPECT_EQ(slurp(d / "period"), "2500000\n");
    EXPECT_EQ(slurp(d / "duty_cycle"), "900000\n");
    EXPECT_EQ(slurp(d / "enable"), "1\n");
  }
  out.write({1'000'000, 1'500'000, 2'000'000, 900'000});
  EXPECT_EQ(slurp(chip / "pwm5" / "duty_cycle"), "1500000\n");
  EXPECT_EQ(slurp(chip / "pwm6" / "duty_cycle"), "2000000\n");

  SysfsPwmInput in(cfg);
  const auto f = in.read();
  ASSERT_TRUE(f);
  EXPECT_EQ((*f)[0].duty_ns, 1'000'000u);
  EXPECT_EQ((*f)[1].duty_ns, 1'500'000u);
  EXPECT_EQ((*f)[3].duty_ns, 900'000u);
  EXPECT_EQ((*f)[2].period_ns, 2'500'000u);
  EXPECT_TRUE((*f)[2].enabled);
}

TEST_F(SysfsTree, AnExportedChannelIsNotExportedAgain) {
  for (int m = 4; m < 8; ++m) fs::create_directories(root / "pwmchip2" / ("pwm" + std::to_string(m)));
  SysfsPwmOutput out(cfg);  // create_dirs false: as on sysfs
  out.start(2'500'000, 900'000);
  EXPECT_FALSE(fs::exists(root / "pwmchip2" / "export"));
  EXPECT_EQ(slurp(root / "pwmchip2" / "pwm4" / "enable"), "1\n");
}

TEST_F(SysfsTree, MissingChipOrChannelThatExportDoesNotCreateIsAnError) {
  SysfsPwmOutput out(cfg);  // export writes, but nothing creates pwm4 on a plain filesystem
  EXPECT_THROW(out.start(2'500'000, 900'000), PwmError);
  cfg.chip = 9;
  SysfsPwmOutput other(cfg);
  EXPECT_THROW(other.start(2'500'000, 900'000), PwmError);
}

TEST_F(SysfsTree, InputIsEmptyUntilExportedAndRejectsGarbage) {
  SysfsPwmInput in(cfg);
  EXPECT_FALSE(in.read());
  cfg.create_dirs = true;
  SysfsPwmOutput out(cfg);
  out.start(2'500'000, 900'000);
  EXPECT_TRUE(in.read());
  std::ofstream(root / "pwmchip2" / "pwm4" / "duty_cycle") << "-5\n";
  EXPECT_FALSE(in.read());
  std::ofstream(root / "pwmchip2" / "pwm4" / "duty_cycle") << "12abc\n";
  EXPECT_FALSE(in.read());
}

TEST(SysfsPwmConfig, ChannelsMustBeDistinctIntegers) {
  SysfsPwmConfig c;
  EXPECT_NO_THROW(c.check());
  c.channels = {0.0, 1.0, 1.0, 2.0};
  EXPECT_THROW(c.check(), std::invalid_argument);
  c.channels = {0.0, 1.5, 2.0, 3.0};
  EXPECT_THROW(c.check(), std::invalid_argument);
}

TEST(MemoryPwm, StartWriteRead) {
  MemoryPwm m;
  EXPECT_FALSE(m.read());
  EXPECT_THROW(m.write({1, 1, 1, 1}), PwmError);
  m.start(2'500'000, 900'000);
  ASSERT_TRUE(m.read());
  EXPECT_EQ((*m.read())[3].duty_ns, 900'000u);
  m.write({1'100'000, 1'200'000, 1'300'000, 1'400'000});
  EXPECT_EQ(m.frame()[2].duty_ns, 1'300'000u);
  EXPECT_THROW(m.write({3'000'000, 0, 0, 0}), PwmError);
  EXPECT_EQ(m.frame()[0].duty_ns, 1'100'000u);  // a refused write changes nothing
}

}  // namespace
}  // namespace antiswing::pwm
