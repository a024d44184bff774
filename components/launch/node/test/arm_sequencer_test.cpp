// ArmSequencer: when `antiswing launch --arm` publishes ARM.
#include "antiswing/launch/arm_sequencer.hpp"

#include <gtest/gtest.h>

namespace {

using antiswing::launch::ArmSequencer;
using Phase = ArmSequencer::Phase;

constexpr int kNominal = 0, kWarning = 1, kFailsafe = 2;
constexpr int kDisarmed = 0, kArmed = 1;

TEST(ArmSequencer, WaitsForNominalAndADisarmedMixerThenArmsOnce) {
  ArmSequencer a(1.0, 30.0);
  EXPECT_FALSE(a.step(0.0));  // nothing heard yet
  a.on_mixer(kDisarmed, "");
  a.on_safety(kFailsafe, "FAILSAFE: stale_data");
  EXPECT_FALSE(a.step(0.5));
  EXPECT_EQ(a.phase(), Phase::kWaitNominal);
  a.on_safety(kNominal, "");
  EXPECT_TRUE(a.step(1.0));
  EXPECT_EQ(a.phase(), Phase::kArming);
  EXPECT_FALSE(a.step(1.1));  // not again before the retry period
  a.on_mixer(kArmed, "ARM command");
  EXPECT_FALSE(a.step(1.2));
  EXPECT_EQ(a.phase(), Phase::kArmed);
  EXPECT_DOUBLE_EQ(a.armed_at(), 1.2);
  EXPECT_EQ(a.commands_sent(), 1);
  EXPECT_FALSE(a.step(5.0));
}

TEST(ArmSequencer, ResendsAfterARefusalOnlyWhileNominal) {
  ArmSequencer a(1.0, 30.0);
  a.on_mixer(kDisarmed, "");
  a.on_safety(kNominal, "");
  EXPECT_TRUE(a.step(0.0));
  a.on_mixer(kDisarmed, "ARM refused: no fresh control/wrench");
  EXPECT_FALSE(a.step(0.5));
  EXPECT_TRUE(a.step(1.0));
  a.on_safety(kWarning, "WARNING: position_error");
  EXPECT_FALSE(a.step(2.5));  // not NOMINAL: no ARM
  a.on_safety(kNominal, "");
  EXPECT_TRUE(a.step(2.6));
  EXPECT_EQ(a.commands_sent(), 3);
}

TEST(ArmSequencer, GivesUpAfterTheTimeoutNamingWhy) {
  ArmSequencer never_nominal(1.0, 10.0);
  never_nominal.on_mixer(kDisarmed, "");
  never_nominal.on_safety(kFailsafe, "FAILSAFE: liveness: estimator");
  EXPECT_FALSE(never_nominal.step(0.0));
  EXPECT_FALSE(never_nominal.step(10.5));
  EXPECT_EQ(never_nominal.phase(), Phase::kFailed);
  EXPECT_NE(never_nominal.why().find("safety never NOMINAL within 10 s (last: FAILSAFE: FAILSAFE: liveness"),
            std::string::npos)
      << never_nominal.why();

  ArmSequencer refused(1.0, 10.0);
  refused.on_mixer(kDisarmed, "ARM refused: no fresh control/wrench");
  refused.on_safety(kNominal, "");
  EXPECT_TRUE(refused.step(0.0));
  EXPECT_FALSE(refused.step(10.5));
  EXPECT_EQ(refused.phase(), Phase::kFailed);
  EXPECT_NE(refused.why().find("the mixer did not arm within 10 s (last: DISARMED: ARM refused: no fresh"),
            std::string::npos)
      << refused.why();

  ArmSequencer silent(1.0, 10.0);
  EXPECT_FALSE(silent.step(0.0));
  EXPECT_FALSE(silent.step(11.0));
  EXPECT_NE(silent.why().find("no safety/status received"), std::string::npos) << silent.why();
}

}  // namespace
