// Unit tests of the linear margins (antiswing margins): the linearisation against the law's
// printed form, worked by hand, and the loop models against closed-form results.
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/control/cable_estimate.hpp"
#include "antiswing/control/factory.hpp"
#include "antiswing/tools/margins.hpp"

namespace antiswing::tools {
namespace {

constexpr double kG = 9.80665;

control::AntiSwingParams params() {
  control::AntiSwingParams p;
  p.upsilon_a = {2.0, 3.0, 4.0, 1.0, 1.0, 1.0};
  p.gamma_a = {5.0, 6.0, 7.0, 1.0, 1.0, 1.0};
  p.lambda = {1.5, 2.5, 3.5, 1.0, 1.0, 1.0};
  p.b_hat = {1.2, 1.8, 2.4, 0.02, 0.02, 0.04};
  p.b_hat_reading = control::BHatReading::kNominalInertia;
  p.upsilon_u = {0.03, 0.05};
  p.gamma_u = {-0.02, 0.04};
  p.swing_scale = 10.0;
  p.swing_sign = -1.0;
  p.gravity_ff_mass = 1.7;
  p.mass_min = 1.0;
  p.mass_max = 3.0;
  p.attitude_loop = control::AttitudeLoop::kInnerPd;
  p.attitude.kp = {40.0, 50.0, 20.0};
  p.attitude.kd = {9.0, 11.0, 8.0};
  p.attitude.inertia = {0.01, 0.02, 0.03};
  return p;
}

TEST(Margins, TheLinearisationIsTheLawsLinearPartAsPrinted) {
  // Row i of (2.6)-(2.8) with the nominal_inertia reading (gain g_i = b_i / Upsilon_i):
  //   r = Y e' + G e + Yu s alpha' + Gu s alpha,  S_r = G e' + Gu s alpha',  tau = g (-lambda r - S_r)
  // so  kp = g lambda G,  kd = g (lambda Y + G),  k_swing = -g lambda Gu s,
  //     k_swing_rate = -g (lambda Yu + Gu) s   (s = swing_sign swing_scale = -10).
  // x: g = 1.2/2 = 0.6: kp = 0.6*1.5*5 = 4.5, kd = 0.6*(3 + 5) = 4.8,
  //    k_swing = -0.6*1.5*(-0.02)*(-10) = -0.18, k_swing_rate = -0.6*(0.045 - 0.02)*(-10) = 0.15.
  // y: g = 1.8/3 = 0.6: kp = 0.6*2.5*6 = 9, kd = 0.6*(7.5 + 6) = 8.1,
  //    k_swing = -0.6*2.5*0.04*(-10) = 0.6, k_swing_rate = -0.6*(0.125 + 0.04)*(-10) = 0.99.
  // z: g = 2.4/4 = 0.6: kp = 0.6*3.5*7 = 14.7, kd = 0.6*(14 + 7) = 12.6.
  // Cascade at hover: theta_d = atan2(F_x, m_ff g), so d theta_d / d F_x = 1/(1.7 g); the same for
  // -phi_d and F_y. Inner PD at hover: torque = J (kp e - kd eta'): pitch J_yy, roll J_xx, yaw J_zz.
  const LinearisedAntiSwing l = linearise(params());
  EXPECT_NEAR(l.x.kp, 4.5, 1e-6);
  EXPECT_NEAR(l.x.kd, 4.8, 1e-6);
  EXPECT_NEAR(l.x.k_swing, -0.18, 1e-6);
  EXPECT_NEAR(l.x.k_swing_rate, 0.15, 1e-6);
  EXPECT_NEAR(l.y.kp, 9.0, 1e-6);
  EXPECT_NEAR(l.y.kd, 8.1, 1e-6);
  EXPECT_NEAR(l.y.k_swing, 0.6, 1e-6);
  EXPECT_NEAR(l.y.k_swing_rate, 0.99, 1e-6);
  EXPECT_NEAR(l.x.tilt_per_newton, 1.0 / (1.7 * kG), 1e-6);
  EXPECT_NEAR(l.y.tilt_per_newton, 1.0 / (1.7 * kG), 1e-6);
  EXPECT_NEAR(l.x.torque_kp, 0.02 * 50.0, 1e-6);
  EXPECT_NEAR(l.x.torque_kd, 0.02 * 11.0, 1e-6);
  EXPECT_NEAR(l.y.torque_kp, 0.01 * 40.0, 1e-6);
  EXPECT_NEAR(l.y.torque_kd, 0.01 * 9.0, 1e-6);
  EXPECT_NEAR(l.z.kp, 14.7, 1e-6);
  EXPECT_NEAR(l.z.kd, 12.6, 1e-6);
  EXPECT_NEAR(l.yaw.kp, 0.03 * 20.0, 1e-6);
  EXPECT_NEAR(l.yaw.kd, 0.03 * 8.0, 1e-6);

  auto rows = params();
  rows.attitude_loop = control::AttitudeLoop::kThesisRows;
  EXPECT_THROW(linearise(rows), std::invalid_argument);
}

LoopPoint fast_point() {
  LoopPoint p;
  p.rate_hz = 1000.0;
  p.rotor_tau = 1e-4;
  return p;
}

TEST(Margins, APdOnAMassWithoutDelayDecaysAtItsContinuousRate) {
  // 2 e'' + 2 e' + 8 e = 0: s = -0.5 +- j sqrt(4 - 0.25) = -0.5 +- 1.9365j.
  const Growth g = axis_growth(AxisLaw{8.0, 2.0}, 2.0, fast_point());
  EXPECT_NEAR(g.rate, -0.5, 0.01);
  EXPECT_NEAR(g.frequency, std::sqrt(3.75), 0.02);
}

TEST(Margins, ADelayedRateLoopLosesStabilityAtItsAnalyticDelayLimit) {
  // v' = -10 v(t - d) is stable iff 10 d < pi/2 (d < 0.157 s); it crosses at 10 rad/s. The
  // position is a free integrator (kp = 0): growth 0 while the rate loop is stable.
  LoopPoint p = fast_point();
  p.state_latency = 0.14;
  EXPECT_LT(axis_growth(AxisLaw{0.0, 10.0}, 1.0, p).rate, 1e-6);
  p.state_latency = 0.175;
  const Growth g = axis_growth(AxisLaw{0.0, 10.0}, 1.0, p);
  EXPECT_GT(g.rate, 0.05);
  EXPECT_NEAR(g.frequency, 9.0, 1.5);
  // The command path counts as the measurement path does.
  p.state_latency = 0.0;
  p.command_latency = 0.175;
  EXPECT_NEAR(axis_growth(AxisLaw{0.0, 10.0}, 1.0, p).rate, g.rate, 0.05);
}

/// A 0.3 kg payload on 0.5 m under the fast point's vehicle (1.5 kg, 1.8 kg in all).
LoopPoint pendulum_point() {
  LoopPoint p = fast_point();
  p.payload_mass = 0.3;
  p.cable_length = 0.5;
  return p;
}

/// A stiff attitude loop (20 rad/s, critically damped) and no other feedback: tilt per newton
/// of the whole 1.8 kg.
LateralLaw stiff_attitude_law() {
  LateralLaw law;
  law.tilt_per_newton = 1.0 / (1.8 * kG);
  law.torque_kp = 0.0125 * 400.0;
  law.torque_kd = 0.0125 * 40.0;
  return law;
}

TEST(Margins, FeedingTheSwingRateForwardDampsThePendulumAndBackwardPumpsIt) {
  // A stiff attitude loop without position feedback: the vehicle translates freely (growth 0
  // from its integrators), and F = c alpha' moves it after the payload. The pendulum row
  // L alpha'' = -g alpha - x'' with x'' ~ F / m gains damping for c > 0 and loses it for c < 0.
  LoopPoint p = pendulum_point();
  LateralLaw law = stiff_attitude_law();
  law.k_swing_rate = 0.5;
  EXPECT_LT(lateral_growth(law, p).rate, 1e-6);
  law.k_swing_rate = -0.5;
  const Growth g = lateral_growth(law, p);
  EXPECT_GT(g.rate, 0.05);
  // the pendulum of a free vehicle: sqrt(g (M + m) / (M L)) = sqrt(9.81 * 1.8 / 0.75) = 4.85 rad/s
  EXPECT_NEAR(g.frequency, std::sqrt(kG * 1.8 / (1.5 * 0.5)), 0.3);
}

// The swing share tells the two kinds of slow lateral mode apart: a pendulum pumped by a
// backward swing-rate feedback is the swing's (share near 1), and a soft position loop under a
// damped pendulum is the vehicle's (share near 0). envelope_margins reports it at the worst corner.
TEST(Margins, TheSwingShareTellsASwingModeFromAPositionMode) {
  LoopPoint p = pendulum_point();
  LateralLaw law = stiff_attitude_law();
  law.k_swing_rate = -0.5;  // pumps the pendulum: the growing mode is the swing
  EXPECT_GT(lateral_swing_share(law, p), 0.5);
  law.k_swing_rate = 0.5;  // damps it; a soft position loop (real pole near kp / kd) is the slowest
  law.kp = 0.05;
  law.kd = 1.0;
  EXPECT_LT(lateral_swing_share(law, p), 0.2);
  p.payload_mass = 0.0;
  EXPECT_DOUBLE_EQ(lateral_swing_share(law, p), 0.0);

  EnvelopeConfig env;
  env.ranges.rates_hz = {250.0};
  sim::VehicleParams nominal;
  MarginOptions opt;
  opt.cable_points = 2;
  const LinearisedAntiSwing lin = linearise(params());
  const auto rows = envelope_margins(lin, env, nominal, opt);
  EXPECT_DOUBLE_EQ(rows[0].worst.swing_share, lateral_swing_share(lin.x, rows[0].worst_point));
  EXPECT_DOUBLE_EQ(rows[1].worst.swing_share, lateral_swing_share(lin.y, rows[1].worst_point));
  EXPECT_DOUBLE_EQ(rows[2].worst.swing_share, 0.0);
  ASSERT_EQ(rows[0].share_by_cable.size(), 2U);  // per cable, at that cable's worst corner
  for (const double v : rows[0].share_by_cable) {
    EXPECT_GT(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  EXPECT_TRUE(rows[2].share_by_cable.empty());
}

TEST(Margins, TheEnvelopeCornersCoverEveryLoopAndRate) {
  EnvelopeConfig env;
  env.ranges.rates_hz = {120.0, 500.0};
  sim::VehicleParams nominal;
  MarginOptions opt;
  opt.cable_points = 2;
  const auto rows = envelope_margins(linearise(params()), env, nominal, opt);
  ASSERT_EQ(rows.size(), 4U);
  // per rate: 2 masses x 2 inertias x 2 rotors x 2 IMU x 2 command x 2 extra = 64 corners;
  // lateral: no payload once, each of 2 payloads x 2 cables x 2 swing latencies: 9 per corner
  EXPECT_EQ(rows[0].corners, 2 * 64 * 9);
  EXPECT_EQ(rows[2].corners, 2 * 64 * 2);
  EXPECT_EQ(rows[3].corners, 2 * 64);
  for (const auto& r : rows) {
    ASSERT_EQ(r.worst_by_rate.size(), 2U);
    EXPECT_TRUE(std::isfinite(r.worst.rate)) << r.loop;
    EXPECT_DOUBLE_EQ(std::max(r.worst_by_rate[0], r.worst_by_rate[1]), r.worst.rate) << r.loop;
  }
  ASSERT_EQ(rows[0].worst_by_cable.size(), 2U);
  EXPECT_TRUE(rows[2].worst_by_cable.empty());
  EXPECT_LE(std::max(rows[0].worst_by_cable[0], rows[0].worst_by_cable[1]), rows[0].worst.rate);
  // more delay never helps these loops at their worst corner
  opt.hops = 2;
  const auto late = envelope_margins(linearise(params()), env, nominal, opt);
  for (std::size_t i = 0; i < rows.size(); ++i)
    EXPECT_GE(late[i].worst.rate, rows[i].worst.rate - 1e-9) << rows[i].loop;
  const std::string t = margins_table(rows, env.ranges.rates_hz, margin_cables(env, opt));
  EXPECT_NE(t.find("| 0.30 m | 1.20 m |"), std::string::npos) << t;
  EXPECT_NE(t.find("| lateral x |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 120 Hz | 500 Hz |"), std::string::npos) << t;
}

// A scheduled law's estimate holds where the last swing left it when the payload is gone, so a
// no-payload corner is flown with every cable's law and counts once, at the worst of them: a
// per-cable law that only destabilises the bare vehicle (its position gain's sign flipped) makes
// the no-payload corners grow and adds no corner.
TEST(Margins, ANoPayloadCornerIsFlownWithEveryCablesLawAndCountsOnce) {
  EnvelopeConfig env;
  env.ranges.rates_hz = {250.0};
  env.ranges.payload_mass = {0.2, 0.2};
  env.ranges.rotor_time_constant = {0.02, 0.02};  // mild corners, where the law decays everywhere
  env.ranges.imu_latency = {0.001, 0.001};
  env.ranges.swing_latency = {0.002, 0.004};
  env.ranges.command_latency = {0.0, 0.0};
  env.ranges.extra_periods = {0.0, 0.0};
  sim::VehicleParams nominal;
  MarginOptions opt;
  opt.cable_points = 2;
  const LinearisedAntiSwing good = linearise(params());
  const auto base = envelope_margins(std::vector<LinearisedAntiSwing>{good, good}, env, nominal, opt);
  LinearisedAntiSwing bad = good;
  bad.x.kp = -good.x.kp;
  const auto mixed = envelope_margins(std::vector<LinearisedAntiSwing>{good, bad}, env, nominal, opt);
  EXPECT_EQ(mixed[0].corners, base[0].corners);
  EXPECT_EQ(base[0].growing, 0);
  // per corner of the other ranges: no payload once, 1 payload x 2 cables x 2 swing latencies;
  // the bad law grows at its cable's 2 and at the no-payload one: 3 of 5
  EXPECT_EQ(5 * mixed[0].growing, 3 * mixed[0].corners);
  EXPECT_DOUBLE_EQ(mixed[1].worst.rate, base[1].worst.rate);  // y untouched
}

TEST(Margins, TheShippedVerticalAndYawLoopsDecayAtEveryCornerOfTheEvaluationEnvelope) {
  // docs/results.md, "Linear margins": the searched vertical row and yaw PD (kept as
  // checks/as_searched) grew at corners of eval.yaml's own ranges; the shipped ones decay at
  // every corner, also with two control periods of the graph's hops.
  const std::filesystem::path root(ANTISWING_SOURCE_DIR);
  const auto env = config::load_file<EnvelopeConfig>(root / "config/envelope/eval.yaml");
  const auto nominal = config::load_file<sim::VehicleParams>(root / env.vehicle);
  MarginOptions opt;
  opt.cable_points = 1;
  opt.hops = 2;
  const auto load = [&](const std::string& name) {
    return linearise(
        config::load_file<control::ControllerConfig>(root / "config/controller" / (name + ".yaml")).anti_swing);
  };
  const auto shipped = envelope_margins(load("anti_swing"), env, nominal, opt);
  EXPECT_EQ(shipped[2].growing, 0) << "vertical, worst " << shipped[2].worst.rate;
  EXPECT_EQ(shipped[3].growing, 0) << "yaw, worst " << shipped[3].worst.rate;
  const auto searched = envelope_margins(load("checks/as_searched"), env, nominal, opt);
  EXPECT_GT(searched[2].growing, 0);
  EXPECT_GT(searched[3].growing, 0);
}

TEST(Margins, TheShippedSwingScheduleDecaysAtEveryLateralCornerWhereTheFixedPairGrows) {
  // docs/results.md, "Swing schedule": with the estimate held at each cable (7 from 0.3 to
  // 1.2 m, so the interpolated points count too) the shipped schedule's lateral loop decays at
  // every corner of eval.yaml; the same law with its fixed pair (the table removed) grows at the
  // 0.3 m corners.
  const std::filesystem::path root(ANTISWING_SOURCE_DIR);
  const auto env = config::load_file<EnvelopeConfig>(root / "config/envelope/eval.yaml");
  const auto nominal = config::load_file<sim::VehicleParams>(root / env.vehicle);
  auto p = config::load_file<control::ControllerConfig>(root / "config/controller/anti_swing.yaml").anti_swing;
  ASSERT_FALSE(p.swing_schedule.cable.empty());
  MarginOptions opt;
  opt.cable_points = 7;
  std::vector<LinearisedAntiSwing> per_cable;
  for (const double L : margin_cables(env, opt)) per_cable.push_back(linearise(p, L));
  const auto scheduled = envelope_margins(per_cable, env, nominal, opt);
  EXPECT_EQ(scheduled[0].growing, 0) << "lateral x, worst " << scheduled[0].worst.rate;
  EXPECT_EQ(scheduled[1].growing, 0) << "lateral y, worst " << scheduled[1].worst.rate;
  p.swing_schedule = {};
  const auto fixed = envelope_margins(linearise(p), env, nominal, opt);
  EXPECT_GT(fixed[0].growing, 0);
  EXPECT_GT(fixed[0].worst_by_cable.front(), 0.0);
}

// A pendulum on a vehicle with a fast attitude loop and no position feedback, driven by
// F = c alpha' only: with a light payload x'' = F / m, so L alpha'' + (c / m) alpha' + g alpha = 0
// decays at sigma = c / (2 m L). A push peaking at A settles below 2 deg when A e^(-sigma t) does,
// so pushes of 40 and 10 deg settle ln(4) / sigma apart (up to half a swing period, the spacing of
// the peaks that cross the threshold).
TEST(Margins, APushSettlesAtThePendulumsDecayAndAnUndampedOneNever) {
  LoopPoint p = fast_point();
  p.payload_mass = 0.01;
  p.cable_length = 0.5;
  const double m = p.vehicle_mass + p.payload_mass;
  LateralLaw law;
  law.tilt_per_newton = 1.0 / (m * kG);
  law.torque_kp = 0.0125 * 1e4;  // 100 rad/s
  law.torque_kd = 0.0125 * 200.0;
  EXPECT_DOUBLE_EQ(lateral_push_settling(law, p, 40.0), kPushSettlingHorizon);  // c = 0: undamped
  law.k_swing_rate = 0.5;
  const double sigma = 0.5 / (2.0 * m * 0.5);
  const double half_period = M_PI / std::sqrt(kG / 0.5);
  const double t40 = lateral_push_settling(law, p, 40.0), t10 = lateral_push_settling(law, p, 10.0);
  EXPECT_NEAR(t40 - t10, std::log(4.0) / sigma, half_period);
  EXPECT_NEAR(t40, std::log(40.0 / 2.0) / sigma, half_period);
  p.payload_mass = 0.0;
  EXPECT_THROW(lateral_push_settling(law, p, 40.0), std::invalid_argument);
  p.payload_mass = 0.01;
  EXPECT_THROW(lateral_push_settling(law, p, 2.0), std::invalid_argument);
}

// antiswing schedule-search at one cable from the table shipped before it, on a small budget:
// the row it returns costs less than its start, keeps the position stiffness floor (without
// the floor it softens the position loop, see the second search), leaves every corner decaying,
// and is the same for the same seed.
TEST(Margins, TheScheduleSearchImprovesItsStartKeepsTheFloorAndIsTheSameForASeed) {
  const std::filesystem::path root(ANTISWING_SOURCE_DIR);
  const auto load_env = [&](const char* f) { return config::load_file<EnvelopeConfig>(root / "config/envelope" / f); };
  const auto tuning = load_env("tune.yaml"), nominal = load_env("margins_nominal.yaml"),
             corners = load_env("eval.yaml");
  const auto vehicle = config::load_file<sim::VehicleParams>(root / tuning.vehicle);
  const auto p =
      config::load_file<control::ControllerConfig>(root / "config/controller/checks/as_margin_table.yaml").anti_swing;
  RowSearchOptions opt;
  opt.cable = 0.6;
  opt.plants = 3;
  opt.budget = 60;
  const double kp_start = linearise(p, 0.6).x.kp;
  opt.kp_min = 0.9 * kp_start;
  const RowSearchResult a = search_lateral_row(p, tuning, nominal, corners, vehicle, opt);
  EXPECT_LT(a.best_cost, a.start_cost);
  // no penalty is active at the row found: its cost is the settling figures alone
  EXPECT_NEAR(a.best_cost, a.mean_settling + 0.5 * a.nominal_settling, 1e-9);
  EXPECT_GE(linearise(with_lateral_row(p, a.best)).x.kp, opt.kp_min - 1e-3);
  EXPECT_LT(a.corner_growth, -opt.corner_decay);
  // the start is the schedule read at the cable
  EXPECT_NEAR(a.start.lambda, control::schedule_at(p.swing_schedule, p.swing_schedule.lambda, 0.6), 1e-12);
  const RowSearchResult b = search_lateral_row(p, tuning, nominal, corners, vehicle, opt);
  EXPECT_DOUBLE_EQ(a.best.lambda, b.best.lambda);
  EXPECT_DOUBLE_EQ(a.best.gamma_a, b.best.gamma_a);
  EXPECT_DOUBLE_EQ(a.best.gamma_u, b.best.gamma_u);
  EXPECT_DOUBLE_EQ(a.best.upsilon_u, b.best.upsilon_u);
  opt.kp_min = 0.0;
  const RowSearchResult soft = search_lateral_row(p, tuning, nominal, corners, vehicle, opt);
  EXPECT_LT(linearise(with_lateral_row(p, soft.best)).x.kp, 0.9 * kp_start - 0.05);
}

}  // namespace
}  // namespace antiswing::tools
