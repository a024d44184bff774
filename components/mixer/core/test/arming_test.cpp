// Unit tests of the arming state machine and the failsafe descent profile: every transition
// and every refusal, the command timeout, the silent monitor.
#include "antiswing/mixer/arming.hpp"

#include <gtest/gtest.h>

namespace antiswing::mixer {
namespace {

constexpr std::int64_t kMs = 1'000'000;  // ns
constexpr std::uint8_t kArm = 0, kDisarm = 1, kKill = 2, kReset = 3;
constexpr std::uint8_t kNominal = 0, kWarning = 1, kFailsafe = 2, kKillLevel = 3;
using S = ArmingState;

class Arming : public ::testing::Test {
 protected:
  ArmingParams params;  // 0.1 s command timeout, 0.5 s monitor timeout, monitor required
  std::unique_ptr<ArmingStateMachine> sm = std::make_unique<ArmingStateMachine>(params);
  void remake() { sm = std::make_unique<ArmingStateMachine>(params); }
  /// A healthy graph at t: safety NOMINAL and a wrench.
  void healthy(std::int64_t t) {
    sm->safety(kNominal, t);
    sm->wrench(t);
  }
  void arm(std::int64_t t) {
    healthy(t);
    ASSERT_FALSE(sm->command(kArm, t).refused) << sm->last_reason();
    ASSERT_EQ(sm->state(), S::kArmed);
  }
  void expect_refused(std::uint8_t kind, std::int64_t t, const std::string& part) {
    const S before = sm->state();
    const auto refusals = sm->refusals();
    const auto transitions = sm->transitions();
    const ArmingEvent& e = sm->command(kind, t);
    EXPECT_TRUE(e.refused);
    EXPECT_EQ(sm->state(), before);
    EXPECT_EQ(sm->refusals(), refusals + 1);
    EXPECT_EQ(sm->transitions(), transitions);
    EXPECT_NE(e.reason.find(part), std::string::npos) << e.reason;
  }
};

TEST_F(Arming, StartsDisarmedAndArmsOnCommandWhenNominal) {
  EXPECT_EQ(sm->state(), S::kDisarmed);
  EXPECT_FALSE(sm->rotors_enabled());
  arm(1000 * kMs);
  EXPECT_TRUE(sm->rotors_enabled());
  EXPECT_EQ(sm->previous_state(), S::kDisarmed);
  EXPECT_EQ(sm->transitions(), 1u);
  EXPECT_EQ(sm->entered_ns(), 1000 * kMs);
  const auto ev = sm->take_events();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].from, S::kDisarmed);
  EXPECT_EQ(ev[0].to, S::kArmed);
  EXPECT_EQ(ev[0].reason, "ARM command");
  EXPECT_TRUE(sm->take_events().empty());
}

TEST_F(Arming, ArmRefusedWithoutSafetyStatus) {
  sm->wrench(0);
  expect_refused(kArm, 0, "no safety/status received");
}

TEST_F(Arming, ArmRefusedWhenTheMonitorIsSilent) {
  sm->safety(kNominal, 0);
  sm->wrench(600 * kMs);
  expect_refused(kArm, 600 * kMs, "safety/status silent");
}

TEST_F(Arming, ArmRefusedInWarningFailsafeKillAndAllowedInWarningWhenConfigured) {
  sm->wrench(0);
  sm->safety(kWarning, 0);
  expect_refused(kArm, 0, "safety state WARNING");
  sm->safety(kFailsafe, 0);
  expect_refused(kArm, 0, "safety state FAILSAFE");
  sm->safety(9, 0);  // unknown value: read as FAILSAFE
  expect_refused(kArm, 0, "safety state FAILSAFE");
  params.arm_on_warning = true;
  remake();
  sm->wrench(0);
  sm->safety(kWarning, 0);
  EXPECT_FALSE(sm->command(kArm, 0).refused);
}

TEST_F(Arming, ArmRefusedWithoutAFreshWrench) {
  sm->safety(kNominal, 0);
  expect_refused(kArm, 0, "no fresh control/wrench");
  sm->wrench(0);
  sm->safety(kNominal, 200 * kMs);
  expect_refused(kArm, 200 * kMs, "no fresh control/wrench");
}

TEST_F(Arming, ArmRefusedWhenNotDisarmed) {
  arm(0);
  expect_refused(kArm, 0, "state ARMED");
  sm->command(kKill, 0);
  expect_refused(kArm, 0, "state KILLED");
}

TEST_F(Arming, WithoutRequiredMonitorArmingNeedsOnlyAWrenchAndSilenceIsNoFailsafe) {
  params.require_monitor = false;
  remake();
  sm->wrench(0);
  EXPECT_FALSE(sm->command(kArm, 0).refused);
  for (std::int64_t t = 0; t <= 2000 * kMs; t += 10 * kMs) {
    sm->wrench(t);
    sm->update(t);
  }
  EXPECT_EQ(sm->state(), S::kArmed);
  sm->command(kDisarm, 2000 * kMs);
  sm->safety(kFailsafe, 2000 * kMs);  // a monitor that did speak still counts
  expect_refused(kArm, 2000 * kMs, "safety state FAILSAFE");
}

TEST_F(Arming, DisarmFromArmedAndFailsafeAndRefusals) {
  expect_refused(kDisarm, 0, "already DISARMED");
  arm(0);
  EXPECT_FALSE(sm->command(kDisarm, 10 * kMs).refused);
  EXPECT_EQ(sm->state(), S::kDisarmed);
  arm(20 * kMs);
  sm->update(200 * kMs);  // command timeout
  ASSERT_EQ(sm->state(), S::kFailsafe);
  EXPECT_FALSE(sm->command(kDisarm, 210 * kMs).refused);
  EXPECT_EQ(sm->state(), S::kDisarmed);
  sm->command(kKill, 220 * kMs);
  expect_refused(kDisarm, 230 * kMs, "only RESET");
}

TEST_F(Arming, KillFromEveryStateIsFinalUntilReset) {
  for (S from : {S::kDisarmed, S::kArmed, S::kFailsafe}) {
    remake();
    if (from != S::kDisarmed) arm(0);
    if (from == S::kFailsafe) sm->safety(kFailsafe, 1 * kMs);
    ASSERT_EQ(sm->state(), from);
    EXPECT_FALSE(sm->command(kKill, 2 * kMs).refused);
    EXPECT_EQ(sm->state(), S::kKilled);
    EXPECT_EQ(sm->previous_state(), from);
    // Nothing but RESET leaves KILLED: not time, not a nominal monitor, not ARM or DISARM.
    healthy(3 * kMs);
    sm->update(5000 * kMs);
    EXPECT_EQ(sm->state(), S::kKilled);
    expect_refused(kKill, 6 * kMs, "already KILLED");
  }
}

TEST_F(Arming, SafetyKillKillsFromEveryStateAndBlocksReset) {
  for (S from : {S::kDisarmed, S::kArmed, S::kFailsafe}) {
    remake();
    if (from != S::kDisarmed) arm(0);
    if (from == S::kFailsafe) sm->safety(kFailsafe, 1 * kMs);
    sm->safety(kKillLevel, 2 * kMs);
    EXPECT_EQ(sm->state(), S::kKilled);
    EXPECT_EQ(sm->last_reason(), "safety/status KILL");
  }
  expect_refused(kReset, 3 * kMs, "safety state KILL");
  sm->safety(kNominal, 4 * kMs);
  EXPECT_FALSE(sm->command(kReset, 5 * kMs).refused);
  EXPECT_EQ(sm->state(), S::kDisarmed);
  EXPECT_EQ(sm->last_reason(), "RESET command");
}

TEST_F(Arming, ResetRefusedOutsideKilled) {
  expect_refused(kReset, 0, "state DISARMED");
  arm(0);
  expect_refused(kReset, 0, "state ARMED");
}

TEST_F(Arming, UnknownCommandKindIsRefused) { expect_refused(42, 0, "unknown kind 42"); }

TEST_F(Arming, CommandTimeoutIsFailsafe) {
  arm(0);
  for (std::int64_t t = 10 * kMs; t <= 100 * kMs; t += 10 * kMs) {
    sm->safety(kNominal, t);
    sm->update(t);  // no wrench since 0: exactly 0.1 s is still fresh
  }
  EXPECT_EQ(sm->state(), S::kArmed);
  sm->update(101 * kMs);
  EXPECT_EQ(sm->state(), S::kFailsafe);
  EXPECT_NE(sm->last_reason().find("command timeout"), std::string::npos) << sm->last_reason();
  // A late wrench does not bring it back.
  sm->wrench(110 * kMs);
  sm->update(110 * kMs);
  EXPECT_EQ(sm->state(), S::kFailsafe);
}

TEST_F(Arming, FreshWrenchesKeepItArmed) {
  arm(0);
  for (std::int64_t t = 0; t <= 3000 * kMs; t += 50 * kMs) {
    healthy(t);
    sm->update(t);
  }
  EXPECT_EQ(sm->state(), S::kArmed);
}

TEST_F(Arming, SilentMonitorIsFailsafe) {
  arm(0);
  for (std::int64_t t = 0; t <= 500 * kMs; t += 10 * kMs) {
    sm->wrench(t);
    sm->update(t);
  }
  EXPECT_EQ(sm->state(), S::kArmed);
  sm->wrench(510 * kMs);
  sm->update(510 * kMs);
  EXPECT_EQ(sm->state(), S::kFailsafe);
  EXPECT_NE(sm->last_reason().find("safety monitor silent"), std::string::npos) << sm->last_reason();
}

TEST_F(Arming, SafetyFailsafeWhileArmedIsFailsafeAndDescentCompleteDisarms) {
  arm(0);
  sm->safety(kWarning, 1 * kMs);
  EXPECT_EQ(sm->state(), S::kArmed);
  sm->safety(kFailsafe, 2 * kMs);
  EXPECT_EQ(sm->state(), S::kFailsafe);
  EXPECT_EQ(sm->last_reason(), "safety/status FAILSAFE");
  sm->safety(kNominal, 3 * kMs);  // latched: a nominal monitor does not re-arm
  EXPECT_EQ(sm->state(), S::kFailsafe);
  expect_refused(kArm, 4 * kMs, "state FAILSAFE");
  sm->descent_complete(5 * kMs);
  EXPECT_EQ(sm->state(), S::kDisarmed);
  EXPECT_EQ(sm->last_reason(), "failsafe descent complete");
  sm->descent_complete(6 * kMs);  // only from FAILSAFE
  EXPECT_EQ(sm->state(), S::kDisarmed);
}

TEST_F(Arming, EveryEventIsRecordedInOrder) {
  sm->command(kArm, 0);  // refused
  arm(1 * kMs);
  sm->command(kKill, 2 * kMs);
  const auto ev = sm->take_events();
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_TRUE(ev[0].refused);
  EXPECT_EQ(ev[1].to, S::kArmed);
  EXPECT_EQ(ev[2].to, S::kKilled);
  EXPECT_EQ(ev[2].t_ns, 2 * kMs);
}

TEST(ArmingParams, BadTimeoutsThrow) {
  ArmingParams p;
  p.command_timeout_s = 0.0;
  EXPECT_THROW(ArmingStateMachine{p}, std::invalid_argument);
}

TEST(DescentProfile, HoldThenLinearRampThenStop) {
  DescentProfile d;
  d.hover_thrust_n = 20.0;
  d.thrust_fraction = 0.9;
  d.hold_s = 2.0;
  d.ramp_s = 1.0;
  EXPECT_DOUBLE_EQ(*d.thrust(0.0), 18.0);
  EXPECT_DOUBLE_EQ(*d.thrust(1.999), 18.0);
  EXPECT_DOUBLE_EQ(*d.thrust(2.5), 9.0);  // halfway down the ramp
  EXPECT_NEAR(*d.thrust(2.75), 4.5, 1e-12);
  EXPECT_FALSE(d.thrust(3.0));
  EXPECT_FALSE(d.thrust(100.0));
  EXPECT_DOUBLE_EQ(*d.thrust(-1.0), 18.0);
  EXPECT_DOUBLE_EQ(d.duration_s(), 3.0);
}

}  // namespace
}  // namespace antiswing::mixer
