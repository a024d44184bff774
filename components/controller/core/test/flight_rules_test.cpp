// Unit tests of the flight rules, without a bus: every mode transition, the FAILSAFE latch and
// descent, stale episodes, the dt bounds, the stamp rules and the plausibility gates.
#include "antiswing/control/flight_rules.hpp"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>

namespace antiswing::control {
namespace {

constexpr std::int64_t kMs = 1'000'000;  // ns
constexpr std::int64_t kS = 1'000'000'000;
constexpr std::uint8_t kNominal = 0, kWarning = 1, kFailsafe = 2, kKill = 3;
using V = StateVerdict;

State8 at(double x, double y, double z, double psi = 0.0) {
  State8 s;
  s.q.setZero();
  s.qd.setZero();
  s.q(0) = x;
  s.q(1) = y;
  s.q(2) = z;
  s.q(idx::kPsi) = psi;
  return s;
}

Setpoint tracked() {
  Setpoint sp;
  sp.p_WB = Vector3d(1.0, 2.0, 3.0);
  sp.psi = 0.5;
  return sp;
}

class Rules : public ::testing::Test {
 protected:
  FlightRulesParams p;  // 250 Hz, 0.1 s stale, dt in [0.5 ms, 20 ms], +50 ms / -500 ms stamps
  FlightRules r{p};
  /// A state stamped ts, seen at node time t (default: t = ts).
  StateDecision feed(std::uint64_t ts, const State8& x = at(0, 0, 1), std::int64_t t = -1, bool valid = true) {
    return r.on_state(t < 0 ? static_cast<std::int64_t>(ts) : t, ts, x, valid, tracked());
  }
};

TEST_F(Rules, TrackUntilTheFirstSafetyStatusThenEveryModeTransition) {
  EXPECT_EQ(r.mode(), FlightMode::kTrack);
  const auto d = feed(1 * kS);
  EXPECT_TRUE(d.step_core);
  EXPECT_EQ(d.setpoint.p_WB, tracked().p_WB);
  // TRACK -> TRACK (WARNING), -> FAILSAFE, -> TRACK, -> KILL (reset), -> FAILSAFE, -> KILL, -> TRACK.
  EXPECT_FALSE(r.safety(kWarning));
  EXPECT_EQ(r.mode(), FlightMode::kTrack);
  EXPECT_FALSE(r.safety(kFailsafe));
  EXPECT_EQ(r.mode(), FlightMode::kFailsafe);
  EXPECT_FALSE(r.safety(kNominal));
  EXPECT_EQ(r.mode(), FlightMode::kTrack);
  EXPECT_TRUE(r.safety(kKill));  // entering KILL: reset the core
  EXPECT_EQ(r.mode(), FlightMode::kKill);
  EXPECT_FALSE(r.safety(kKill));  // staying: no second reset
  EXPECT_FALSE(r.safety(kFailsafe));
  EXPECT_EQ(r.mode(), FlightMode::kFailsafe);
  EXPECT_TRUE(r.safety(kKill));
  EXPECT_FALSE(r.safety(kNominal));
  EXPECT_EQ(r.mode(), FlightMode::kTrack);
  EXPECT_FALSE(r.safety(200));  // unknown value: the cautious reading
  EXPECT_EQ(r.mode(), FlightMode::kFailsafe);
}

TEST_F(Rules, FailsafeLatchesXYYawAndDescendsAtTheRateToTheLandingHeight) {
  feed(1 * kS, at(0, 0, 1));
  r.safety(kFailsafe);
  auto d = feed(1 * kS + 10 * kMs, at(0.4, -0.2, 1.0, 0.3));
  EXPECT_TRUE(d.failsafe_latched);
  EXPECT_EQ(d.setpoint.p_WB, Vector3d(0.4, -0.2, 1.0));
  EXPECT_EQ(d.setpoint.psi, 0.3);
  // 2 s later (states every 20 ms): z0 - 0.3 * 2 = 0.4 m, x/y/psi unchanged though the vehicle moved.
  std::uint64_t ts = 1 * kS + 10 * kMs;
  for (int i = 0; i < 100; ++i) d = feed(ts += 20 * kMs, at(1.0, 1.0, 0.8, -0.3));
  EXPECT_FALSE(d.failsafe_latched);
  EXPECT_NEAR(d.setpoint.p_WB.z(), 0.4, 1e-9);
  EXPECT_EQ(d.setpoint.p_WB.x(), 0.4);
  EXPECT_EQ(d.setpoint.psi, 0.3);
  for (int i = 0; i < 200; ++i) d = feed(ts += 20 * kMs);
  EXPECT_DOUBLE_EQ(d.setpoint.p_WB.z(), 0.1);  // held at the landing height
  // A new FAILSAFE latches anew.
  r.safety(kNominal);
  EXPECT_EQ(feed(ts += 20 * kMs).setpoint.p_WB, tracked().p_WB);
  r.safety(kFailsafe);
  d = feed(ts += 20 * kMs, at(2.0, 0, 0.05));
  EXPECT_TRUE(d.failsafe_latched);
  EXPECT_DOUBLE_EQ(d.setpoint.p_WB.z(), 0.05);  // below the landing height: not lifted
}

TEST_F(Rules, KillBookkeepsStatesButDoesNotStepTheCore) {
  feed(1 * kS);
  r.safety(kKill);
  const auto d = feed(1 * kS + 100 * kMs);
  EXPECT_EQ(d.verdict, V::kAccepted);
  EXPECT_FALSE(d.step_core);
  r.safety(kNominal);
  const auto e = feed(1 * kS + 104 * kMs);
  EXPECT_TRUE(e.step_core);
  EXPECT_NEAR(e.dt, 0.004, 1e-12);  // from the state bookkept in KILL
}

TEST_F(Rules, StaleEpisodeBeginsOnceAndEndsWithAFreshState) {
  EXPECT_FALSE(r.update(0));
  EXPECT_FALSE(r.update(100 * kMs));
  EXPECT_TRUE(r.update(101 * kMs));   // no state at all since the first update
  EXPECT_FALSE(r.update(200 * kMs));  // one episode
  EXPECT_TRUE(r.stale());
  const auto d = feed(300 * kMs);
  EXPECT_TRUE(d.fresh_again);
  EXPECT_FALSE(r.stale());
  EXPECT_FALSE(r.update(400 * kMs));
  EXPECT_TRUE(r.update(401 * kMs));
  // Rejected states do not end an episode.
  feed(500 * kMs, at(1e6, 0, 0));
  EXPECT_TRUE(r.stale());
}

TEST_F(Rules, DtFromStampsWithAnUpperAndALowerBound) {
  auto d = feed(1 * kS);
  EXPECT_DOUBLE_EQ(d.dt, 1.0 / 250.0);  // first state
  d = feed(1 * kS + 4 * kMs);
  EXPECT_NEAR(d.dt, 0.004, 1e-12);
  EXPECT_FALSE(d.dt_clamped);
  d = feed(1 * kS + 104 * kMs);
  EXPECT_DOUBLE_EQ(d.dt, 0.02);
  EXPECT_TRUE(d.dt_clamped);
  // 0.1 ms after the last accepted: too soon, skipped, and the next dt runs from the last accepted.
  d = feed(1 * kS + 104 * kMs + 100'000);
  EXPECT_EQ(d.verdict, V::kTooSoon);
  EXPECT_FALSE(is_rejection(d.verdict));
  EXPECT_FALSE(d.step_core);
  d = feed(1 * kS + 108 * kMs);
  EXPECT_NEAR(d.dt, 0.004, 1e-12);
  // The first state's 1/rate_hz obeys the bounds too.
  p.rate_hz = 10.0;
  FlightRules slow(p);
  EXPECT_DOUBLE_EQ(slow.on_state(kS, kS, at(0, 0, 1), true, tracked()).dt, 0.02);
}

TEST_F(Rules, DuplicateOutOfOrderInvalidAndNonFinite) {
  feed(1 * kS);
  EXPECT_EQ(feed(1 * kS).verdict, V::kDuplicate);
  EXPECT_FALSE(is_rejection(V::kDuplicate));
  EXPECT_EQ(feed(1 * kS - 4 * kMs, at(0, 0, 1), 1 * kS).verdict, V::kOutOfOrder);
  EXPECT_EQ(feed(1 * kS + 4 * kMs, at(0, 0, 1), -1, false).verdict, V::kInvalid);
  State8 nan = at(0, 0, 1);
  nan.qd(7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(feed(1 * kS + 8 * kMs, nan).verdict, V::kNonFinite);
  for (V v : {V::kOutOfOrder, V::kInvalid, V::kNonFinite}) EXPECT_TRUE(is_rejection(v));
  EXPECT_EQ(r.last_stamp(), static_cast<std::uint64_t>(1 * kS));  // nothing rejected was taken
}

TEST_F(Rules, StampsFarFromTheNodeClockAreRejectedWithoutLockingOut) {
  feed(10 * kS);
  const std::int64_t t = 10 * kS + 4 * kMs;
  // 1 s ahead, an hour ahead, the largest 64-bit value: rejected.
  EXPECT_EQ(feed(static_cast<std::uint64_t>(t + 1 * kS), at(0, 0, 1), t).verdict, V::kFuture);
  EXPECT_EQ(feed(static_cast<std::uint64_t>(t) + 3600ULL * kS, at(0, 0, 1), t).verdict, V::kFuture);
  EXPECT_EQ(feed(std::numeric_limits<std::uint64_t>::max(), at(0, 0, 1), t).verdict, V::kFuture);
  // 1 s behind: too old.
  EXPECT_EQ(feed(static_cast<std::uint64_t>(t - 1 * kS), at(0, 0, 1), t).verdict, V::kTooOld);
  // Within 50 ms ahead: accepted (a sensor clock slightly ahead); the next normal sample too.
  auto d = feed(static_cast<std::uint64_t>(t + 40 * kMs), at(0, 0, 1), t);
  EXPECT_EQ(d.verdict, V::kAccepted);
  EXPECT_NEAR(d.dt, 0.02, 1e-12);  // 44 ms clamped
  d = feed(static_cast<std::uint64_t>(t + 44 * kMs), at(0, 0, 1), t + 44 * kMs);
  EXPECT_EQ(d.verdict, V::kAccepted);
  EXPECT_NEAR(d.dt, 0.004, 1e-12);  // the rejected stamps did not poison dt
  // Stamps near 0 with the node clock near 0: no underflow.
  FlightRules fresh(p);
  EXPECT_EQ(fresh.on_state(0, 0, at(0, 0, 1), true, tracked()).verdict, V::kAccepted);
}

TEST(Plausibility, EveryGroupOfTheGate) {
  const StateLimits l;
  EXPECT_TRUE(plausible(at(0, 0, 1), l));
  auto with = [](int i, double v, bool rate) {
    State8 s = at(0, 0, 1);
    (rate ? s.qd : s.q)(i) = v;
    return s;
  };
  EXPECT_FALSE(plausible(with(0, 1e6, false), l));  // 1e6 m glitch
  EXPECT_FALSE(plausible(with(2, 1e300, false), l));
  EXPECT_FALSE(plausible(with(1, DBL_MAX, false), l));
  EXPECT_FALSE(plausible(with(idx::kAlphaX, 1e154, false), l));  // swing angle
  EXPECT_FALSE(plausible(with(idx::kPhi, 1.6, false), l));       // tilt
  EXPECT_FALSE(plausible(with(idx::kPsi, 1e3, false), l));       // yaw
  EXPECT_FALSE(plausible(with(0, 31.0, true), l));               // velocity
  EXPECT_FALSE(plausible(with(idx::kAlphaY, 51.0, true), l));    // swing rate
  EXPECT_TRUE(plausible(with(idx::kAlphaY, 1.5, false), l));
  EXPECT_TRUE(plausible(with(idx::kPsi, 7.0, false), l));  // unwrapped yaw
}

TEST(Plausibility, OutputsAndStatus) {
  const OutputLimits l;
  Wrench w;
  w.u1 = 17.0;
  w.tau_B = Vector3d(0.1, -0.1, 0.01);
  EXPECT_TRUE(plausible(w, l));
  w.u1 = 1e300;
  EXPECT_FALSE(plausible(w, l));
  w.u1 = 17.0;
  w.tau_B.y() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(plausible(w, l));
  ControllerStatus s;
  EXPECT_TRUE(finite(s));
  s.kappa_hat[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(finite(s));
}

TEST(FlightRulesParams, BadBoundsThrow) {
  FlightRulesParams p;
  p.min_dt_s = 0.05;  // above max_dt_s
  EXPECT_THROW(FlightRules{p}, std::invalid_argument);
}

}  // namespace
}  // namespace antiswing::control
