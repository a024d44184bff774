#include "antiswing/simulator/plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "antiswing/math/rotation.hpp"
#include "hover_hold.hpp"

namespace antiswing::sim {
namespace {

using math::kGravity;
using testing::no_drag;

/// Random state away from the coordinate singularities (|theta|, |alpha_y| < 80 deg).
State8 random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-2.0, 2.0), ang(-1.4, 1.4), yaw(-3.1, 3.1), rate(-2.0, 2.0);
  State8 s;
  for (int i = 0; i < 3; ++i) s.q[i] = pos(rng);
  s.q[idx::kPhi] = ang(rng);
  s.q[idx::kTheta] = ang(rng);
  s.q[idx::kPsi] = yaw(rng);
  s.q[idx::kAlphaX] = ang(rng);
  s.q[idx::kAlphaY] = ang(rng);
  for (int i = 0; i < 8; ++i) s.qd[i] = rate(rng);
  return s;
}

TEST(Plant, MassMatrixSymmetricPositiveDefinite) {
  Plant plant(VehicleParams{});
  std::mt19937_64 rng(11);
  double min_eig = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2000; ++k) {
    const State8 s = random_state(rng);
    const Matrix8d M = plant.mass_matrix(s.q);
    ASSERT_EQ((M - M.transpose()).norm(), 0.0);
    const double e = Eigen::SelfAdjointEigenSolver<Matrix8d>(M).eigenvalues().minCoeff();
    ASSERT_GT(e, 0.0) << "state " << s.q.transpose();
    min_eig = std::min(min_eig, e);
  }
  EXPECT_GT(min_eig, 0.0);
}

TEST(Plant, MassMatrixMatchesModelNotesEntries) {
  const VehicleParams p;
  Plant plant(p);
  std::mt19937_64 rng(3);
  const double Mq = p.mass_vehicle, m = p.mass_payload, L = p.cable_length;
  for (int k = 0; k < 50; ++k) {
    const State8 s = random_state(rng);
    const double ax = s.q[6], ay = s.q[7];
    const Matrix8d M = plant.mass_matrix(s.q);
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(M(i, i), Mq + m);
    EXPECT_NEAR(M(0, 6), m * L * std::cos(ax) * std::cos(ay), 1e-15);
    EXPECT_NEAR(M(0, 7), -m * L * std::sin(ax) * std::sin(ay), 1e-15);
    EXPECT_NEAR(M(1, 6), 0.0, 1e-15);
    EXPECT_NEAR(M(1, 7), m * L * std::cos(ay), 1e-15);
    EXPECT_NEAR(M(2, 6), m * L * std::sin(ax) * std::cos(ay), 1e-15);
    EXPECT_NEAR(M(2, 7), m * L * std::cos(ax) * std::sin(ay), 1e-15);
    EXPECT_NEAR(M(6, 6), m * L * L * std::cos(ay) * std::cos(ay), 1e-15);
    EXPECT_NEAR(M(6, 7), 0.0, 1e-15);
    EXPECT_NEAR(M(7, 7), m * L * L, 1e-15);
    const Matrix3d W = math::euler_rate_to_body_rate(s.q[3], s.q[4]);
    EXPECT_LT((M.block<3, 3>(3, 3) - W.transpose() * p.inertia_matrix() * W).norm(), 1e-15);
    EXPECT_EQ((M.block<3, 3>(0, 3).norm()), 0.0);
    EXPECT_EQ((M.block<3, 2>(3, 6).norm()), 0.0);
  }
}

/// V(q) = (M_q + m_L) g z - m_L g L cos(ax) cos(ay).
double potential(const VehicleParams& p, const Vector8d& q) {
  return (p.mass_vehicle + p.mass_payload) * kGravity * q[2] -
         p.mass_payload * kGravity * p.cable_length * std::cos(q[6]) * std::cos(q[7]);
}

TEST(Plant, GravityIsThePotentialGradient) {
  const VehicleParams p;
  Plant plant(p);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 50; ++k) {
    const State8 s = random_state(rng);
    const Vector8d G = plant.gravity(s.q);
    for (int i = 0; i < 8; ++i) {
      Vector8d qp = s.q, qm = s.q;
      const double h = 1e-6;
      qp[i] += h;
      qm[i] -= h;
      EXPECT_NEAR(G[i], (potential(p, qp) - potential(p, qm)) / (2 * h), 1e-7) << i;
    }
  }
}

TEST(Plant, MdotMinusTwoCIsSkewSymmetric) {
  Plant plant(VehicleParams{});
  std::mt19937_64 rng(7);
  for (int k = 0; k < 200; ++k) {
    const State8 s = random_state(rng);
    const double h = 1e-6;
    const Matrix8d Mdot = (plant.mass_matrix(s.q + h * s.qd) - plant.mass_matrix(s.q - h * s.qd)) / (2 * h);
    const Matrix8d N = Mdot - 2.0 * plant.coriolis(s.q, s.qd);
    EXPECT_LT((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-8) << "state " << s.q.transpose();
    // and C is not trivially zero
    EXPECT_GT(plant.coriolis(s.q, s.qd).norm(), 0.0);
  }
}

TEST(Plant, CoriolisTimesRateEqualsTheMatrixProduct) {
  Plant plant(VehicleParams{});
  std::mt19937_64 rng(19);
  for (int k = 0; k < 100; ++k) {
    const State8 s = random_state(rng);
    const Vector8d a = plant.coriolis(s.q, s.qd) * s.qd;
    EXPECT_LT((plant.coriolis_times_qd(s.q, s.qd) - a).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + a.norm()));
  }
}

TEST(Plant, CoriolisTermMatchesEulerLagrangeNumerically) {
  // C q' = M' q' - dT/dq with T = 1/2 q'^T M(q) q' (Euler-Lagrange equations).
  Plant plant(VehicleParams{});
  std::mt19937_64 rng(9);
  for (int k = 0; k < 100; ++k) {
    const State8 s = random_state(rng);
    const double h = 1e-6;
    const Matrix8d Mdot = (plant.mass_matrix(s.q + h * s.qd) - plant.mass_matrix(s.q - h * s.qd)) / (2 * h);
    Vector8d dT = Vector8d::Zero();
    for (int i = 0; i < 8; ++i) {
      Vector8d qp = s.q, qm = s.q;
      qp[i] += h;
      qm[i] -= h;
      dT[i] = 0.5 * (s.qd.dot(plant.mass_matrix(qp) * s.qd) - s.qd.dot(plant.mass_matrix(qm) * s.qd)) / (2 * h);
    }
    const Vector8d expected = Mdot * s.qd - dT;
    EXPECT_LT((plant.coriolis(s.q, s.qd) * s.qd - expected).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(Plant, EnergyConservedInFreeFallWithoutDamping) {
  VehicleParams p = no_drag();
  p.omega_min = 0.0;
  Plant plant(p);
  State8 s;
  s.q << 0.1, -0.2, 1.0, 0.2, -0.1, 0.3, 0.5, -0.3;
  s.qd << 0.5, -0.3, 0.2, 0.3, 0.2, 0.5, 1.5, -1.0;
  plant.reset(s, Vector4d::Zero());
  const double e0 = plant.energy();
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const StepReport r = plant.step(1e-3, Vector4d::Zero(), Disturbance{});
    ASSERT_TRUE(r.clean());
    worst = std::max(worst, std::abs(plant.energy() - e0));
  }
  EXPECT_LT(worst / std::abs(e0), 1e-6) << "E0 " << e0;
  // The run was not trivial: the vehicle fell and the payload swung about it.
  EXPECT_LT(plant.state().q[2], -400.0);
}

TEST(Plant, EnergyConservedForLargeSwingUnderConstantVerticalThrust) {
  // In free fall the swing feels no gravity; to exercise G on the swing, hold the
  // vehicle level (no torque, no angular rate) under hover thrust: a constant vertical
  // force u1 is conservative with potential -u1 z, so T + V - u1 z is conserved.
  const VehicleParams p = no_drag();
  Plant plant(p);
  State8 s;
  s.q << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.5, -0.4;  // ~29 and ~23 deg
  s.qd << 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0;
  plant.reset(s);
  const Vector4d w = hover_rotor_speeds(p, true);
  const double u1 = plant.rotor_wrench().u1;
  auto total = [&] { return plant.energy() - u1 * plant.state().q[2]; };
  const double e0 = total();
  const double kinetic0 = 0.5 * s.qd.dot(plant.mass_matrix(s.q) * s.qd);
  double worst = 0.0, max_alpha = 0.0;
  for (int k = 0; k < 10000; ++k) {
    ASSERT_TRUE(plant.step(1e-3, w, Disturbance{}).clean());
    worst = std::max(worst, std::abs(total() - e0));
    max_alpha = std::max(max_alpha, std::abs(plant.state().q[6]));
  }
  EXPECT_LT(plant.state().q.segment<3>(3).norm(), 1e-12);  // stayed level
  // Relative to the energy that sloshes between swing, vehicle and gravity.
  const double swing_energy =
      kinetic0 + p.mass_payload * kGravity * p.cable_length * (1.0 - std::cos(0.5) * std::cos(0.4));
  EXPECT_LT(worst / swing_energy, 1e-6) << "worst " << worst;
  EXPECT_GT(max_alpha, 0.45);
}

TEST(Plant, HoverThrustGivesZeroAcceleration) {
  const VehicleParams p;
  Plant plant(p);
  State8 s;
  s.q[2] = 1.0;
  plant.reset(s);  // rotors at hover speed
  EXPECT_LT(plant.acceleration().cwiseAbs().maxCoeff(), 1e-12);
  const Vector4d w = hover_rotor_speeds(p, true);
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(plant.step(1e-3, w, Disturbance{}).clean());
  EXPECT_LT(plant.state().qd.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((plant.state().q - s.q).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(plant.rotor_wrench().u1, (p.mass_vehicle + p.mass_payload) * kGravity, 1e-9);
  EXPECT_NEAR(plant.cable_tension(), p.mass_payload * kGravity, 1e-9);
  // Without payload the hover speed is lower and again balances.
  plant.set_payload_attached(false);
  plant.reset(s);
  EXPECT_LT(plant.acceleration().cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(plant.rotor_speeds()[0], w[0]);
}

TEST(Plant, TiltedThrustAcceleratesInTheTiltDirection) {
  Plant plant(no_drag());
  State8 s;
  s.q[idx::kTheta] = 0.1;  // pitch: thrust tilts toward +X_W
  s.q[idx::kPhi] = 0.1;    // roll: thrust tilts toward -Y_W
  plant.set_payload_attached(false);
  plant.reset(s);
  EXPECT_GT(plant.acceleration()[0], 0.5);
  EXPECT_LT(plant.acceleration()[1], -0.5);
}

/// Period of the swing angle from upward zero crossings (linear interpolation).
double swing_frequency(int axis) {
  const VehicleParams p = no_drag();
  Plant plant(p);
  State8 s;
  s.q[2] = 1.0;
  s.q[axis] = 1.0 * math::kDegToRad;
  plant.reset(s);
  const Vector4d w = hover_rotor_speeds(p, true);
  const double dt = 1e-3;
  std::vector<double> crossings;
  double prev = plant.state().q[axis];
  for (int k = 1; k <= 12000; ++k) {  // 12 s, about 8 periods
    plant.step(dt, w, Disturbance{});
    const double a = plant.state().q[axis];
    if (prev < 0.0 && a >= 0.0) crossings.push_back((k - 1) * dt + dt * (-prev) / (a - prev));
    prev = a;
  }
  if (crossings.size() < 3) return 0.0;
  const double period = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  return 2.0 * 3.14159265358979323846 / period;
}

TEST(Plant, SmallAngleSwingFrequencyMatchesFreeFloatingPendulum) {
  const VehicleParams p;
  const double expected = std::sqrt(kGravity * (p.mass_vehicle + p.mass_payload) / (p.mass_vehicle * p.cable_length));
  const double wx = swing_frequency(idx::kAlphaX);
  const double wy = swing_frequency(idx::kAlphaY);
  EXPECT_NEAR(wx / expected, 1.0, 0.01) << wx << " vs " << expected;
  EXPECT_NEAR(wy / expected, 1.0, 0.01) << wy << " vs " << expected;
  // And it is not the fixed-pivot pendulum sqrt(g/L), 6 % lower here.
  EXPECT_GT(std::abs(wx / std::sqrt(kGravity / p.cable_length) - 1.0), 0.03);
}

TEST(Plant, GeneralizedForcesDoTheVirtualWorkOfTheirPointForces) {
  const VehicleParams p = no_drag();
  Plant plant(p);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> f(-5.0, 5.0);
  for (int k = 0; k < 100; ++k) {
    const State8 s = random_state(rng);
    plant.reset(s);
    const Vector4d no_rotor = Vector4d::Zero();
    Disturbance d;
    d.f_payload_W = Vector3d(f(rng), f(rng), f(rng));
    const Vector3d v_L = plant.v_WL();
    EXPECT_NEAR(plant.generalized_force(s.q, s.qd, no_rotor, d).dot(s.qd), d.f_payload_W.dot(v_L), 1e-9);
    d = Disturbance{};
    d.f_body_W = Vector3d(f(rng), f(rng), f(rng));
    EXPECT_NEAR(plant.generalized_force(s.q, s.qd, no_rotor, d).dot(s.qd), d.f_body_W.dot(s.qd.head<3>()), 1e-9);
    d = Disturbance{};
    d.tau_body_B = Vector3d(f(rng), f(rng), f(rng));
    const Vector3d omega_B = math::euler_rate_to_body_rate(s.q[3], s.q[4]) * s.qd.segment<3>(3);
    EXPECT_NEAR(plant.generalized_force(s.q, s.qd, no_rotor, d).dot(s.qd), d.tau_body_B.dot(omega_B), 1e-9);
  }
}

TEST(Plant, DragOpposesAirRelativeVelocity) {
  VehicleParams p;
  p.drag_lin_vehicle = 0.1;
  Plant plant(p);
  State8 s;
  s.q[2] = 1.0;
  plant.reset(s);
  Disturbance d;
  d.wind_W = Vector3d(0.0, 3.0, 0.0);
  const Vector8d Q = plant.generalized_force(s.q, s.qd, Vector4d::Zero(), d);
  const double k = p.drag_quad_vehicle + p.drag_quad_payload;
  EXPECT_NEAR(Q[1], 0.1 * 3.0 + k * 9.0, 1e-12);  // wind pushes along +Y
  EXPECT_NEAR(Q[idx::kAlphaY], p.cable_length * p.drag_quad_payload * 9.0, 1e-12);
}

TEST(Plant, RotorsFollowFirstOrderLagAndLimits) {
  const VehicleParams p;
  Plant plant(p);
  State8 s;
  s.q[2] = 1.0;
  plant.reset(s, Vector4d::Constant(300.0));
  const Vector4d cmd = Vector4d::Constant(500.0);
  const int n = static_cast<int>(std::lround(p.rotor_time_constant / 1e-3));
  for (int k = 0; k < n; ++k) plant.step(1e-3, cmd, Disturbance{});
  const double expected = 500.0 - 200.0 * std::exp(-1.0);
  EXPECT_NEAR(plant.rotor_speeds()[0], expected, 1e-6);
  const StepReport r = plant.step(1e-3, Vector4d(2000.0, 0.0, 500.0, -5.0), Disturbance{});
  EXPECT_EQ(r.rotors_saturated, 3);
  for (int k = 0; k < 500; ++k) plant.step(1e-3, Vector4d(2000.0, 0.0, 500.0, -5.0), Disturbance{});
  EXPECT_NEAR(plant.rotor_speeds()[0], p.omega_max, 1e-3);
  EXPECT_NEAR(plant.rotor_speeds()[1], p.omega_min, 1e-3);
  EXPECT_NEAR(plant.rotor_speeds()[3], p.omega_min, 1e-3);
}

TEST(Plant, UnclaspKeepsVehicleVelocityAndStateFinite) {
  const VehicleParams p;
  Plant plant(p);
  State8 s;
  s.q << 0.0, 0.0, 1.0, 0.05, -0.02, 0.1, 0.3, -0.2;
  s.qd << 0.4, -0.2, 0.1, 0.1, 0.0, 0.0, 1.0, 0.5;
  plant.reset(s);
  const Vector3d v_before = plant.state().qd.head<3>();
  plant.set_payload_attached(false);
  EXPECT_FALSE(plant.payload_attached());
  EXPECT_EQ(plant.state().qd.head<3>(), v_before);
  EXPECT_EQ(plant.state().q.head<6>(), s.q.head<6>());
  EXPECT_TRUE((plant.momentum() - p.mass_vehicle * v_before).norm() < 1e-15);
  const Vector4d w = hover_rotor_speeds(p, false);
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(plant.step(1e-3, w, Disturbance{}).clean());
  EXPECT_TRUE(plant.state().q.allFinite());
  EXPECT_EQ(plant.state().q.tail<2>(), Vector2d::Zero());
  EXPECT_EQ(plant.cable_tension(), 0.0);
}

TEST(Plant, ClaspConservesMomentumAndPayloadMovesWithVehicle) {
  const VehicleParams p;
  Plant plant(p);
  plant.set_payload_attached(false);
  State8 s;
  s.q << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  s.qd << 0.5, -0.3, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0;
  plant.reset(s);
  const Vector3d v_L0(0.1, 0.0, -0.1);  // the payload as the person hands it over
  const Vector3d p_before = plant.momentum() + p.mass_payload * v_L0;
  plant.set_payload_attached(true, v_L0);
  EXPECT_TRUE(plant.payload_attached());
  EXPECT_LT((plant.momentum() - p_before).norm(), 1e-14);
  EXPECT_LT((plant.v_WL() - plant.state().qd.head<3>()).norm(), 1e-15);
  EXPECT_EQ(plant.state().q.tail<2>(), Vector2d::Zero());
  // The default clasp picks up a payload at rest: the vehicle slows by M_q/(M_q+m_L).
  Plant other(p);
  other.set_payload_attached(false);
  other.reset(s);
  other.set_payload_attached(true);
  EXPECT_LT((other.state().qd.head<3>() - s.qd.head<3>() * p.mass_vehicle / (p.mass_vehicle + p.mass_payload)).norm(),
            1e-15);
  const Vector4d w = hover_rotor_speeds(p, true);
  for (int k = 0; k < 2000; ++k) ASSERT_TRUE(plant.step(1e-3, w, Disturbance{}).clean());
  EXPECT_TRUE(plant.state().q.allFinite() && plant.state().qd.allFinite());
}

TEST(Plant, SlackCableIsDetectedAndCounted) {
  const VehicleParams p;
  Plant plant(p);
  State8 s;
  s.q[2] = 1.0;
  plant.reset(s);
  Disturbance d;
  d.f_payload_W = Vector3d(0.0, 0.0, 2.0 * p.mass_payload * kGravity);  // lifts the payload
  const StepReport r = plant.step(1e-3, hover_rotor_speeds(p, true), d);
  EXPECT_TRUE(r.cable_slack);
  EXPECT_LT(r.cable_tension, 0.0);
  EXPECT_EQ(plant.counters().slack_steps, 1u);
  const StepReport ok = plant.step(1e-3, hover_rotor_speeds(p, true), Disturbance{});
  EXPECT_FALSE(ok.cable_slack);
  EXPECT_EQ(plant.counters().slack_steps, 1u);
}

TEST(Plant, FuzzedCommandsAndDisturbancesAreRejectedOrSaturatedNeverCrash) {
  const VehicleParams p;
  Plant plant(p);
  State8 s;
  s.q[2] = 1.0;
  plant.reset(s);
  std::mt19937_64 rng(17);
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double specials[] = {nan, inf, -inf, 1e300, -1e300, 1e9, -1.0, 0.0, 450.0, 700.0};
  std::uniform_int_distribution<int> pick(0, 9), coin(0, 3);
  std::uniform_real_distribution<double> dts(-0.01, 0.2);
  std::uint64_t expect_rejected = 0, expect_bad_dt = 0, expect_dist_rejected = 0;
  for (int k = 0; k < 20000; ++k) {
    Vector4d cmd;
    for (int i = 0; i < 4; ++i) cmd[i] = specials[pick(rng)];
    Disturbance d;
    if (coin(rng) == 0) d.f_payload_W = Vector3d(specials[pick(rng)], 0.0, 0.0);
    if (coin(rng) == 0) d.wind_W = Vector3d(0.0, specials[pick(rng)], 0.0);
    if (coin(rng) == 0) d.tau_body_B = Vector3d(0.0, 0.0, specials[pick(rng)]);
    const double dt = coin(rng) == 0 ? (coin(rng) == 0 ? nan : dts(rng)) : 1e-3;
    const bool bad_dt = !(dt > 0.0 && dt <= 0.1);
    const bool bad_cmd = !cmd.allFinite();
    const bool bad_dist = !d.f_payload_W.allFinite() || !d.wind_W.allFinite() || !d.tau_body_B.allFinite();
    const StepReport r = plant.step(dt, cmd, d);
    ASSERT_TRUE(plant.state().q.allFinite() && plant.state().qd.allFinite() && plant.rotor_speeds().allFinite());
    ASSERT_EQ(r.dt_rejected, bad_dt);
    if (bad_dt) {
      ++expect_bad_dt;
      continue;
    }
    ASSERT_EQ(r.command_rejected, bad_cmd);
    ASSERT_EQ(r.disturbance_rejected, bad_dist);
    expect_rejected += bad_cmd;
    expect_dist_rejected += bad_dist;
    ASSERT_GE(plant.rotor_speeds().minCoeff(), 0.0);
    ASSERT_LE(plant.rotor_speeds().maxCoeff(), p.omega_max);
  }
  EXPECT_EQ(plant.counters().commands_rejected, expect_rejected);
  EXPECT_EQ(plant.counters().dt_rejected, expect_bad_dt);
  EXPECT_EQ(plant.counters().disturbances_rejected, expect_dist_rejected);
  EXPECT_GT(plant.counters().commands_saturated, 0u);
  EXPECT_GT(plant.counters().disturbances_saturated, 0u);
  EXPECT_GT(expect_rejected, 0u);
}

TEST(Plant, ConstructorRejectsBadParameters) {
  VehicleParams p;
  p.rotor_spin[2] = 0.5;
  EXPECT_THROW(Plant{p}, std::invalid_argument);
  p = VehicleParams{};
  p.omega_min = 1000.0;
  EXPECT_THROW(Plant{p}, std::invalid_argument);
  p = VehicleParams{};
  p.rotor_angle_deg = {45.0, 45.0, 225.0, 225.0};
  EXPECT_THROW(Plant{p}, std::invalid_argument);
}

}  // namespace
}  // namespace antiswing::sim
