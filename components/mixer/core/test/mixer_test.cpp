#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "antiswing/mixer/mixer.hpp"

namespace antiswing::mixer {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCt = 1.2e-5, kL = 0.225, kCm = 0.016;

math::RotorGeometry quad_x() {
  math::RotorGeometry g;
  g.arm_length = kL;
  g.thrust_coeff = kCt;
  g.moment_coeff = kCm;
  g.angle = {kPi / 4, 3 * kPi / 4, 5 * kPi / 4, 7 * kPi / 4};
  g.spin = {-1, 1, -1, 1};
  return g;
}

MixerParams params() {
  MixerParams p;
  p.geometry = quad_x();
  p.omega_min = 100.0;
  p.omega_max = 900.0;
  return p;
}

TEST(Effectiveness, QuadXMatchesHandComputedMatrix) {
  // Rotor 1 front-left, 2 back-left, 3 back-right, 4 front-right (45, 135, 225, 315 deg).
  // Roll torque = y_i f_i, pitch torque = -x_i f_i, with x_i, y_i = +-l/sqrt(2).
  const double h = kCt * kL / std::sqrt(2.0), m = kCt * kCm;
  Matrix4d expected;
  expected << kCt, kCt, kCt, kCt,  //
      h, h, -h, -h,                //
      -h, h, h, -h,                //
      -m, m, -m, m;
  EXPECT_TRUE(math::effectiveness(quad_x()).isApprox(expected, 1e-12)) << math::effectiveness(quad_x());
}

TEST(Effectiveness, PlusGeometryIsThesisEq11) {
  math::RotorGeometry g = quad_x();
  g.angle = {0.0, kPi / 2, kPi, 3 * kPi / 2};
  const double l = kL * kCt, m = kCt * kCm;
  Matrix4d thesis;               // eq. (1.1) verbatim
  thesis << kCt, kCt, kCt, kCt,  //
      0, l, 0, -l,               //
      -l, 0, l, 0,               //
      -m, m, -m, m;
  EXPECT_TRUE(math::effectiveness(g).isApprox(thesis, 1e-12)) << math::effectiveness(g);
}

TEST(Mixer, FeasibleWrenchIsRecovered) {
  Mixer mixer(params());
  Wrench w;
  w.u1 = 1.7 * 9.81;
  w.tau_B = Vector3d(0.05, -0.08, 0.01);
  const Allocation& a = mixer.allocate(w);
  EXPECT_FALSE(a.saturation.any());
  EXPECT_NEAR(a.achieved.u1, w.u1, 1e-9);
  EXPECT_TRUE(a.achieved.tau_B.isApprox(w.tau_B, 1e-9));
  EXPECT_TRUE((mixer.effectiveness() * a.omega_sq).isApprox(Vector4d(w.u1, 0.05, -0.08, 0.01), 1e-9));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.omega(i) * a.omega(i), a.omega_sq(i), 1e-6);
}

TEST(Mixer, YawIsGivenUpBeforeRollPitchAndThrust) {
  Mixer mixer(params());
  Wrench w;
  w.u1 = 1.7 * 9.81;
  w.tau_B = Vector3d(0.2, 0.0, 0.5);  // yaw far beyond the yaw authority at this thrust
  const Allocation& a = mixer.allocate(w);
  EXPECT_TRUE(a.saturation.yaw_reduced);
  EXPECT_FALSE(a.saturation.roll_pitch_reduced);
  EXPECT_FALSE(a.saturation.thrust_changed);
  EXPECT_NEAR(a.achieved.u1, w.u1, 1e-9);
  EXPECT_NEAR(a.achieved.tau_B.x(), 0.2, 1e-9);
  EXPECT_LT(a.achieved.tau_B.z(), 0.5);
  EXPECT_GT(a.achieved.tau_B.z(), 0.0);  // the remaining headroom is used
  EXPECT_NEAR(a.saturation.yaw_scale, a.achieved.tau_B.z() / 0.5, 1e-9);
  // Some rotor sits on a limit: the headroom really is used up.
  EXPECT_TRUE((a.omega.array() >= 900.0 - 1e-6).any() || (a.omega.array() <= 100.0 + 1e-6).any());
}

TEST(Mixer, AirmodeShiftsCollectiveToKeepRollPitch) {
  Mixer mixer(params());
  const double u_max = mixer.max_thrust();
  Wrench w;
  w.u1 = 0.97 * u_max;                // near full thrust
  w.tau_B = Vector3d(0.4, 0.0, 0.0);  // roll that needs a rotor above omega_max at this thrust
  const Allocation& a = mixer.allocate(w);
  EXPECT_FALSE(a.saturation.roll_pitch_reduced);
  EXPECT_NEAR(a.achieved.tau_B.x(), 0.4, 1e-9);
  EXPECT_TRUE(a.saturation.thrust_changed);
  EXPECT_LT(a.saturation.thrust_delta, 0.0);
  EXPECT_LE(a.omega.maxCoeff(), 900.0 + 1e-9);
}

TEST(Mixer, RollPitchScaledOnlyWhenNoCollectiveHoldsThem) {
  Mixer mixer(params());
  Wrench w;
  w.u1 = 10.0;
  w.tau_B = Vector3d(5.0, 5.0, 0.3);  // far beyond the differential authority
  const Allocation& a = mixer.allocate(w);
  EXPECT_TRUE(a.saturation.roll_pitch_reduced);
  EXPECT_LT(a.saturation.roll_pitch_scale, 1.0);
  // Direction of the roll/pitch torque is kept.
  EXPECT_NEAR(a.achieved.tau_B.x(), a.achieved.tau_B.y(), 1e-9);
  EXPECT_NEAR(a.achieved.tau_B.x(), 5.0 * a.saturation.roll_pitch_scale, 1e-9);
  // Full spread used: yaw gets nothing.
  EXPECT_NEAR(a.achieved.tau_B.z(), 0.0, 1e-9);
  EXPECT_NEAR(a.omega.maxCoeff(), 900.0, 1e-6);
  EXPECT_NEAR(a.omega.minCoeff(), 100.0, 1e-6);
}

TEST(Mixer, LimitsAlwaysHold) {
  Mixer mixer(params());
  for (double u1 : {-5.0, 0.0, 3.0, 17.0, 60.0})
    for (double tx : {-3.0, 0.0, 0.1, 3.0})
      for (double tz : {-1.0, 0.0, 0.02, 1.0}) {
        Wrench w;
        w.u1 = u1;
        w.tau_B = Vector3d(tx, -0.5 * tx, tz);
        const Allocation& a = mixer.allocate(w);
        EXPECT_GE(a.omega.minCoeff(), 100.0 - 1e-9);
        EXPECT_LE(a.omega.maxCoeff(), 900.0 + 1e-9);
      }
}

TEST(Mixer, NonFiniteRequestIsRejectedAndCounted) {
  Mixer mixer(params());
  Wrench good;
  good.u1 = 15.0;
  bool ok = false;
  const Vector4d before = mixer.allocate(good, &ok).omega;
  EXPECT_TRUE(ok);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Wrench w = good;
    w.tau_B.y() = bad;
    const Allocation& a = mixer.allocate(w, &ok);
    EXPECT_FALSE(ok);
    EXPECT_EQ(a.omega, before);
  }
  EXPECT_EQ(mixer.status().rejected_inputs, 2u);
  EXPECT_EQ(mixer.status().allocations, 1u);
}

TEST(Mixer, BadLimitsThrow) {
  MixerParams p = params();
  p.omega_max = 50.0;
  EXPECT_THROW(Mixer{p}, std::invalid_argument);
}

}  // namespace
}  // namespace antiswing::mixer

namespace antiswing::mixer {
namespace {

constexpr AxisLimit kFree = AxisLimit::kFree, kUp = AxisLimit::kUpper, kLow = AxisLimit::kLower;

/// The hand-built quad-X effectiveness (independent of math::effectiveness).
Matrix4d hand_b() {
  const double h = kCt * kL / std::sqrt(2.0), m = kCt * kCm;
  Matrix4d b;
  b << kCt, kCt, kCt, kCt, h, h, -h, -h, -h, h, h, -h, -m, m, -m, m;
  return b;
}

TEST(MixerRoundTrip, WrenchToSpeedsToWrenchIsExactWhereUnsaturated) {
  Mixer mixer(params());
  std::uint64_t s = 12345;  // seeded LCG: deterministic wrenches inside the feasible set
  auto uniform = [&s](double lo, double hi) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  int checked = 0;
  for (int k = 0; k < 500; ++k) {
    Wrench w;
    w.u1 = uniform(8.0, 25.0);
    w.tau_B = Vector3d(uniform(-0.3, 0.3), uniform(-0.3, 0.3), uniform(-0.05, 0.05));
    const Allocation& a = mixer.allocate(w);
    if (a.saturation.any()) continue;
    ++checked;
    const Vector4d back = hand_b() * a.omega.cwiseProduct(a.omega);  // from the speeds, not omega_sq
    EXPECT_NEAR(back(0), w.u1, 1e-9 * w.u1);
    EXPECT_NEAR(back(1), w.tau_B.x(), 1e-9);
    EXPECT_NEAR(back(2), w.tau_B.y(), 1e-9);
    EXPECT_NEAR(back(3), w.tau_B.z(), 1e-9);
    for (AxisLimit l : a.saturation.limit) EXPECT_EQ(l, kFree);
    EXPECT_EQ(a.saturation.unallocated, Vector4d::Zero());
  }
  EXPECT_GT(checked, 300);  // most of the draws are feasible: the test really checks
}

TEST(MixerSignedStatus, YawUpperAndLowerWithItsUnallocatedAmount) {
  Mixer mixer(params());
  Wrench w;
  w.u1 = 1.7 * 9.81;
  w.tau_B = Vector3d(0.0, 0.0, 0.5);
  const Allocation& up = mixer.allocate(w);
  EXPECT_EQ(up.saturation.limit[kYaw], kUp);
  EXPECT_EQ(up.saturation.limit[kRoll], kFree);
  EXPECT_EQ(up.saturation.limit[kPitch], kFree);
  EXPECT_EQ(up.saturation.limit[kThrust], kFree);
  EXPECT_NEAR(up.saturation.unallocated(kYaw), 0.5 - up.achieved.tau_B.z(), 1e-12);
  EXPECT_GT(up.saturation.unallocated(kYaw), 0.0);
  w.tau_B.z() = -0.5;
  const Allocation& low = mixer.allocate(w);
  EXPECT_EQ(low.saturation.limit[kYaw], kLow);
  EXPECT_LT(low.saturation.unallocated(kYaw), 0.0);
}

TEST(MixerSignedStatus, ThrustAboveMaximumIsUpperAndBelowIdleIsLower) {
  Mixer mixer(params());
  Wrench w;
  w.u1 = 2.0 * mixer.max_thrust();
  const Allocation& up = mixer.allocate(w);
  EXPECT_EQ(up.saturation.limit[kThrust], kUp);
  EXPECT_NEAR(up.saturation.unallocated(kThrust), w.u1 - mixer.max_thrust(), 1e-9);
  w.u1 = 0.0;  // idle rotors give 4 C_T omega_min^2 > 0
  const Allocation& low = mixer.allocate(w);
  EXPECT_EQ(low.saturation.limit[kThrust], kLow);
  EXPECT_NEAR(low.saturation.unallocated(kThrust), -4.0 * kCt * 100.0 * 100.0, 1e-9);
}

TEST(MixerSignedStatus, RollPitchScaledKeepTheirSignsAndThrustIsKeptBeforeThem) {
  Mixer mixer(params());
  Wrench w;
  w.u1 = 10.0;
  w.tau_B = Vector3d(5.0, -5.0, 0.0);
  const Allocation& a = mixer.allocate(w);
  EXPECT_EQ(a.saturation.limit[kRoll], kUp);    // wanted +5, got less
  EXPECT_EQ(a.saturation.limit[kPitch], kLow);  // wanted -5, got more (less negative)
  EXPECT_NEAR(a.saturation.unallocated(kRoll), 5.0 * (1.0 - a.saturation.roll_pitch_scale), 1e-9);
  EXPECT_NEAR(a.saturation.unallocated(kPitch), -5.0 * (1.0 - a.saturation.roll_pitch_scale), 1e-9);
  // Priority: roll/pitch before yaw (yaw got nothing here, and it requested nothing: free).
  EXPECT_EQ(a.saturation.limit[kYaw], kFree);
}

TEST(MixerSignedStatus, PriorityRollPitchThenThrustThenYaw) {
  Mixer mixer(params());
  Wrench w;
  w.u1 = 0.97 * mixer.max_thrust();
  w.tau_B = Vector3d(0.4, 0.0, 0.3);
  const Allocation& a = mixer.allocate(w);
  EXPECT_EQ(a.saturation.limit[kRoll], kFree);  // kept whole
  EXPECT_EQ(a.saturation.limit[kThrust], kUp);  // collective lowered to keep roll
  EXPECT_EQ(a.saturation.limit[kYaw], kUp);     // yaw gets what headroom is left
  EXPECT_NEAR(a.achieved.tau_B.x(), 0.4, 1e-9);
}

}  // namespace
}  // namespace antiswing::mixer
