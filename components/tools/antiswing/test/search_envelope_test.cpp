#include <atomic>
// Unit tests of the CMA-ES (standard test functions) and of the envelope draws and runner.
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/tools/cmaes.hpp"
#include "antiswing/tools/envelope.hpp"
#include "antiswing/tools/metrics.hpp"
#include "antiswing/tools/parallel.hpp"

namespace antiswing::tools {
namespace {

std::filesystem::path repo_file(const std::string& relative) {
  return std::filesystem::path(ANTISWING_SOURCE_DIR) / relative;
}

// Budgets and thresholds are those a correct CMA-ES (Hansen's tutorial defaults,
// lambda = 4 + floor(3 ln n)) reaches with margin: over seeds 1..20 the sphere at 1200
// evaluations ends at 4e-14 .. 2e-11, the ellipsoid at 4000 at 1e-24 .. 1e-14 (one of 20
// at 1e-8), Rosenbrock at 4000 at 5e-25 .. 1e-23. tol_sigma is lowered so that the
// sigma floor (meant for tuning) does not stop the run first.
double sphere(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += (v - 0.3) * (v - 0.3);
  return s;
}

/// Ellipsoid with condition number 1e6: f = sum 1e6^(i/(n-1)) (x_i - 0.4)^2.
double ellipsoid(const std::vector<double>& x) {
  const auto n = static_cast<double>(x.size());
  double s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    s += std::pow(1e6, static_cast<double>(i) / (n - 1.0)) * (x[i] - 0.4) * (x[i] - 0.4);
  return s;
}

/// Rosenbrock in y = 4 x - 2 (x in [0, 1]^n, y in [-2, 2]^n): minimum 0 at y = 1, x = 0.75.
double rosenbrock(const std::vector<double>& x) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double a = 4 * x[i] - 2, b = 4 * x[i + 1] - 2;
    s += 100 * (b - a * a) * (b - a * a) + (1 - a) * (1 - a);
  }
  return s;
}

class CmaesSeeded : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(CmaesSeeded, SphereTo1e10In1200Evaluations) {
  CmaesOptions o;
  o.budget = 1200;
  o.tol_sigma = 1e-12;
  o.rng_seed = GetParam();
  const auto r = cmaes_minimize(sphere, std::vector<double>(6, 0.9), o);
  EXPECT_LT(r.best_f, 1e-10);
  EXPECT_EQ(r.restarts, 0);  // a converging run is not cut short by the stall rule
  for (double v : r.best_x) EXPECT_NEAR(v, 0.3, 1e-4);
  EXPECT_LE(r.evaluations, 1200);
}

TEST_P(CmaesSeeded, IllConditionedEllipsoidTo1e10In4000Evaluations) {
  CmaesOptions o;
  o.budget = 4000;
  o.tol_sigma = 1e-12;
  o.rng_seed = GetParam();
  const auto r = cmaes_minimize(ellipsoid, std::vector<double>(6, 0.9), o);
  EXPECT_LT(r.best_f, 1e-10);
}

TEST_P(CmaesSeeded, RosenbrockToItsMinimumIn4000Evaluations) {
  CmaesOptions o;
  o.budget = 4000;
  o.tol_sigma = 1e-12;
  o.rng_seed = GetParam();
  const auto r = cmaes_minimize(rosenbrock, std::vector<double>(4, 0.3), o);
  EXPECT_LT(r.best_f, 1e-10);
  for (double v : r.best_x) EXPECT_NEAR(v, 0.75, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Seeds, CmaesSeeded, ::testing::Values(1u, 2u, 3u));

TEST(Cmaes, RastriginRestartsFindTheGlobalMinimum) {
  // Rastrigin on y = 10.24 x - 5.12, n = 3, optimum y = 0 (x = 0.5), many local minima:
  // the IPOP restarts (population doubled) happen and improve on a poor start.
  auto f = [](const std::vector<double>& x) {
    double s = 10.0 * static_cast<double>(x.size());
    for (double v : x) {
      const double y = 10.24 * v - 5.12;
      s += y * y - 10.0 * std::cos(2 * M_PI * y);
    }
    return s;
  };
  CmaesOptions o;
  o.budget = 20000;
  o.sigma0 = 0.3;
  const auto r = cmaes_minimize(f, std::vector<double>(3, 0.1), o);
  const double f0 = f(std::vector<double>(3, 0.1));
  EXPECT_LT(r.best_f, f0 / 10.0);
  EXPECT_GE(r.restarts, 1);
}

TEST(Cmaes, OptimumOnTheBoundaryAndDeterministicForASeed) {
  auto f = [](const std::vector<double>& x) { return x[0] + (x[1] - 0.5) * (x[1] - 0.5); };  // x0 -> 0 (edge)
  CmaesOptions o;
  o.budget = 600;
  const auto a = cmaes_minimize(f, {0.8, 0.2}, o), b = cmaes_minimize(f, {0.8, 0.2}, o);
  EXPECT_LT(a.best_x[0], 1e-3);
  EXPECT_GE(a.best_x[0], 0.0);
  EXPECT_EQ(a.best_x, b.best_x);
  EXPECT_EQ(a.best_f, b.best_f);
}

TEST(Envelope, DrawsStayInTheRangesAndTuningAndEvalShareNoSeed) {
  const auto ev = config::load_file<EnvelopeConfig>(repo_file("config/envelope/eval.yaml"));
  const auto tu = config::load_file<EnvelopeConfig>(repo_file("config/envelope/tune.yaml"));
  EXPECT_TRUE(ev.evaluation);
  EXPECT_FALSE(tu.evaluation);
  EXPECT_TRUE(ev.first_seed + static_cast<std::uint64_t>(ev.cases) <= tu.first_seed ||
              tu.first_seed + static_cast<std::uint64_t>(tu.cases) <= ev.first_seed);
  const sim::VehicleParams nominal;
  std::set<std::string> kinds;
  std::set<double> rates;
  int capped = 0;
  for (int k = 0; k < 200; ++k) {
    const EnvelopeCase c = draw_case(ev, nominal, k);
    kinds.insert(c.kind);
    rates.insert(c.rate_hz);
    EXPECT_GE(c.vehicle.cable_length, 0.3);
    EXPECT_LE(c.vehicle.cable_length, 1.2);
    EXPECT_LE(c.vehicle.mass_payload, 0.5);
    EXPECT_GE(c.vehicle.mass_vehicle, 1.5 * 0.8 - 1e-12);
    EXPECT_LE(c.vehicle.mass_vehicle, 1.5 * 1.2 + 1e-12);
    EXPECT_LE(c.scenario.sensors.imu.latency, 0.015);
    EXPECT_LE(c.scenario.sensors.mocap.latency, 0.03);
    EXPECT_GE(c.scenario.command_latency, 1.0 / c.rate_hz - 1e-12);  // at least one extra control period
    EXPECT_LE(c.scenario.command_latency, 0.01 + 2.0 / c.rate_hz + 1e-12);
    EXPECT_NEAR(c.t_last_end, last_disturbance_end(c.scenario), 1e-12);
    if (c.kind == "hover_empty") {
      EXPECT_FALSE(c.scenario.payload_attached);
      EXPECT_DOUBLE_EQ(c.scenario.duration, 60.0);
    }
    for (const auto& e : c.scenario.events)
      if (e.kind == sim::EventKind::kPush) {
        const double impulse = std::hypot(e.force[0], e.force[1]) * e.duration;
        EXPECT_LE(impulse, 0.5 + 1e-9);
        // push_max_dv: the payload's velocity change is at most 2.5 m/s x sqrt(L / 0.6 m), the
        // thesis's cable: dv / sqrt(g L) <= 2.5 / sqrt(9.81 x 0.6) = 1.03 on every cable.
        const double dv_max = 2.5 * std::sqrt(c.vehicle.cable_length / 0.6);
        EXPECT_LE(impulse / c.vehicle.mass_payload, dv_max + 1e-9);
        if (impulse / c.vehicle.mass_payload > dv_max - 1e-9) ++capped;
      }
  }
  EXPECT_GT(capped, 0);  // the cap acts on some light payloads (0.5 N s / 0.05 kg would be 10 m/s)
  EXPECT_EQ(kinds.size(), 5u);
  EXPECT_EQ(rates.size(), 5u);
  // Same index, same draw.
  EXPECT_EQ(draw_case(ev, nominal, 17).summary, draw_case(ev, nominal, 17).summary);
  EXPECT_NE(draw_case(ev, nominal, 17).summary, draw_case(tu, nominal, 17).summary);
}

/// tune.yaml without its corners: the plain draws the corner tests compare against.
EnvelopeConfig plain_tune() {
  auto c = config::load_file<EnvelopeConfig>(repo_file("config/envelope/tune.yaml"));
  c.corner_every = 0;
  c.swing_corner_every = 0;
  return c;
}

// corner_every 5: cases 4, 9, ... are delay corners (the slow, late, light end of every range),
// with the class and disturbances of the plain draw; every other case is the plain draw.
TEST(Envelope, EveryNthCaseIsADelayCornerAndTheOtherDrawsStayAsTheyWere) {
  const EnvelopeConfig plain = plain_tune();
  EnvelopeConfig cornered = plain;
  cornered.corner_every = 5;
  const sim::VehicleParams nominal;
  for (int k = 0; k < 20; ++k) {
    const EnvelopeCase a = draw_case(plain, nominal, k);
    const EnvelopeCase b = draw_case(cornered, nominal, k);
    EXPECT_FALSE(a.corner);
    EXPECT_EQ(a.kind, b.kind);
    ASSERT_EQ(a.scenario.events.size(), b.scenario.events.size());
    for (std::size_t i = 0; i < a.scenario.events.size(); ++i)
      EXPECT_EQ(a.scenario.events[i].t, b.scenario.events[i].t);
    EXPECT_EQ(a.vehicle.mass_payload, b.vehicle.mass_payload);
    EXPECT_EQ(a.vehicle.cable_length, b.vehicle.cable_length);
    if (k % 5 != 4) {
      EXPECT_FALSE(b.corner) << k;
      EXPECT_EQ(a.summary, b.summary) << k;
      continue;
    }
    EXPECT_TRUE(b.corner) << k;
    EXPECT_EQ(b.rate_hz, 120.0);
    EXPECT_DOUBLE_EQ(b.vehicle.mass_vehicle, nominal.mass_vehicle * 0.8);
    EXPECT_DOUBLE_EQ(b.vehicle.inertia[0], nominal.inertia[0] * 0.8);
    EXPECT_DOUBLE_EQ(b.vehicle.rotor_time_constant, 0.05);
    EXPECT_DOUBLE_EQ(b.scenario.sensors.imu.latency, 0.015);
    EXPECT_DOUBLE_EQ(b.scenario.sensors.swing.latency, 0.015);
    EXPECT_DOUBLE_EQ(b.scenario.sensors.mocap.latency, 0.03);
    EXPECT_DOUBLE_EQ(b.scenario.command_latency, 0.01 + 2.0 / 120.0);
    EXPECT_EQ(b.summary.rfind("corner ", 0), 0u) << b.summary;
  }
}

// corner_depth 0.5: a corner moves half-way from its own draw towards that end; the rate is the
// lowest, the disturbances are the plain draw's.
TEST(Envelope, APartialCornerLiesBetweenItsDrawAndTheEnd) {
  const EnvelopeConfig plain = plain_tune();
  EnvelopeConfig half = plain;
  half.corner_every = 5;
  half.corner_depth = 0.5;
  const sim::VehicleParams nominal;
  for (int k = 4; k < 20; k += 5) {
    const EnvelopeCase a = draw_case(plain, nominal, k);
    const EnvelopeCase b = draw_case(half, nominal, k);
    ASSERT_TRUE(b.corner) << k;
    EXPECT_EQ(b.rate_hz, 120.0);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.vehicle.mass_payload, b.vehicle.mass_payload);
    // Hand values: half-way, e.g. a drawn IMU latency of 3 ms goes to (3 + 15) / 2 = 9 ms.
    EXPECT_NEAR(b.vehicle.mass_vehicle, 0.5 * (a.vehicle.mass_vehicle + 0.8 * nominal.mass_vehicle), 1e-12);
    EXPECT_NEAR(b.vehicle.inertia[2], 0.5 * (a.vehicle.inertia[2] + 0.8 * nominal.inertia[2]), 1e-15);
    EXPECT_NEAR(b.vehicle.rotor_time_constant, 0.5 * (a.vehicle.rotor_time_constant + 0.05), 1e-15);
    EXPECT_NEAR(b.scenario.sensors.imu.latency, 0.5 * (a.scenario.sensors.imu.latency + 0.015), 1e-15);
    EXPECT_NEAR(b.scenario.sensors.swing.latency, 0.5 * (a.scenario.sensors.swing.latency + 0.015), 1e-15);
    EXPECT_NEAR(b.scenario.sensors.mocap.latency, 0.5 * (a.scenario.sensors.mocap.latency + 0.03), 1e-15);
    EXPECT_NEAR(b.scenario.command_latency, 0.5 * (a.scenario.command_latency + 0.01 + 2.0 / 120.0), 1e-15);
    EXPECT_LT(b.scenario.sensors.imu.latency, 0.015);
  }
  // The tuning envelope with corners is tune.yaml's draws, every 4th a delay corner and every
  // 5th a swing corner at 0.7, flown 12 s after the last disturbance.
  const auto tc = config::load_file<EnvelopeConfig>(repo_file("config/envelope/tune_corners.yaml"));
  EXPECT_FALSE(tc.evaluation);
  EXPECT_EQ(tc.first_seed, plain.first_seed);
  EXPECT_EQ(tc.corner_every, 4);
  EXPECT_EQ(tc.swing_corner_every, 5);
  EXPECT_DOUBLE_EQ(tc.corner_depth, 0.7);
  EXPECT_DOUBLE_EQ(tc.classes.settle_window, 12.0);
  EXPECT_EQ(tc.classes.pushes, plain.classes.pushes);
  EXPECT_EQ(draw_case(tc, nominal, 2).summary, draw_case(plain, nominal, 2).summary);
  EXPECT_TRUE(draw_case(tc, nominal, 3).corner);
  EXPECT_TRUE(draw_case(tc, nominal, 4).swing_corner);
  EnvelopeConfig bad = half;
  bad.corner_depth = 1.5;
  EXPECT_THROW(config::validate(bad, "tune.yaml"), config::ConfigError);
}

// swing_corner_every 3: cases 2, 5, ... get the shortest cable, the heaviest payload and the
// lightest vehicle before their pushes are drawn, so the pushes are capped for that plant; the
// times and the other draws stay the plain draw's.
TEST(Envelope, ASwingCornerIsTheFastestPendulumAndItsPushesAreCappedForIt) {
  const EnvelopeConfig plain = plain_tune();
  EnvelopeConfig sc = plain;
  sc.swing_corner_every = 3;
  const sim::VehicleParams nominal;
  int pushes = 0;
  for (int k = 0; k < 30; ++k) {
    const EnvelopeCase a = draw_case(plain, nominal, k);
    const EnvelopeCase b = draw_case(sc, nominal, k);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.rate_hz, b.rate_hz);
    EXPECT_EQ(a.scenario.sensors.imu.latency, b.scenario.sensors.imu.latency);
    ASSERT_EQ(a.scenario.events.size(), b.scenario.events.size());
    if (k % 3 != 2) {
      EXPECT_FALSE(b.swing_corner) << k;
      EXPECT_EQ(a.summary, b.summary) << k;
      continue;
    }
    EXPECT_TRUE(b.swing_corner) << k;
    EXPECT_FALSE(b.corner) << k;
    EXPECT_DOUBLE_EQ(b.vehicle.mass_payload, 0.5);
    EXPECT_DOUBLE_EQ(b.vehicle.cable_length, 0.3);
    EXPECT_DOUBLE_EQ(b.vehicle.mass_vehicle, 0.8 * nominal.mass_vehicle);
    EXPECT_NE(b.summary.find("swing corner "), std::string::npos) << b.summary;
    // Push cap for 0.5 kg on 0.3 m: 2.5 m/s x sqrt(0.3 / 0.6) x 0.5 kg = 0.884 N s > 0.5 N s, the
    // largest drawn impulse: every push is its drawn impulse, at least the plain case's.
    for (std::size_t i = 0; i < b.scenario.events.size(); ++i) {
      const auto& ea = a.scenario.events[i];
      const auto& eb = b.scenario.events[i];
      EXPECT_EQ(ea.t, eb.t);
      if (eb.kind != sim::EventKind::kPush) continue;
      ++pushes;
      const double ia = std::hypot(ea.force[0], ea.force[1]) * ea.duration;
      const double ib = std::hypot(eb.force[0], eb.force[1]) * eb.duration;
      EXPECT_LE(ib, 0.5 + 1e-9);
      EXPECT_GE(ib, ia - 1e-9);
    }
  }
  EXPECT_GT(pushes, 2);
}

TEST(ParallelFor, EveryIndexRunsOnceOnAnyNumberOfThreadsAndAnErrorIsRethrown) {
  for (int jobs : {1, 2, 5, 40}) {
    std::vector<std::atomic<int>> hits(37);
    parallel_for(37, jobs, [&hits](int i) { ++hits[static_cast<std::size_t>(i)]; });
    for (const auto& h : hits) EXPECT_EQ(h.load(), 1) << jobs;
  }
  std::atomic<int> calls{0};
  EXPECT_THROW(parallel_for(50, 3,
                            [&calls](int i) {
                              ++calls;
                              if (i == 4) throw std::runtime_error("case 4");
                            }),
               std::runtime_error);
  EXPECT_GE(calls.load(), 5);
  parallel_for(0, 4, [](int) { FAIL() << "no index"; });
}

TEST(Envelope, SettlingIsMeasuredFromAGustAndAClaspToo) {
  // The settling metric covers any last disturbance, not only pushes.
  sim::Scenario s;
  sim::TimelineEvent g;
  g.kind = sim::EventKind::kGust;
  g.t = 2.0;
  g.duration = 1.5;
  s.events.push_back(g);
  EXPECT_DOUBLE_EQ(last_disturbance_end(s), 3.5);
  sim::TimelineEvent c;
  c.kind = sim::EventKind::kClasp;
  c.t = 5.0;
  s.events.push_back(c);
  EXPECT_DOUBLE_EQ(last_disturbance_end(s), 5.0);
  EXPECT_DOUBLE_EQ(first_disturbance_start(s), 2.0);
  sim::TimelineEvent w;
  w.kind = sim::EventKind::kWind;
  w.t = 0.0;
  s.events.push_back(w);
  EXPECT_DOUBLE_EQ(first_disturbance_start(s), 2.0);  // the steady wind is not a disturbance
}

// The report breaks the cases down by cable length (4 equal bins of the range), by payload at
// the end (none, then 3 bins of the mass range) and by control rate: each cell is diverged /
// cases, settled within 3 s / cases with a payload at the end. Four cases, worked by hand:
//   0: L 0.31 m, 0.45 kg, 120 Hz, diverged       -> cable bin 0.3-0.525, payload 0.35-0.5, 120 Hz
//   1: L 0.60 m, 0.10 kg, 250 Hz, settled in 2 s -> 0.525-0.75, 0.05-0.2, 250 Hz
//   2: L 1.20 m, 0.20 kg, 250 Hz, not settled    -> 0.975-1.2 (the range's end), 0.2-0.35, 250 Hz
//   3: L 1.00 m, no payload at the end, 1000 Hz  -> 0.975-1.2, no payload, 1000 Hz
TEST(Envelope, TheReportBreaksTheCasesDownByCableLengthPayloadAndRate) {
  EnvelopeConfig env;
  env.ranges.cable_length = {0.3, 1.2};
  env.ranges.payload_mass = {0.05, 0.5};
  env.ranges.rates_hz = {120.0, 250.0, 1000.0};
  const double L[4] = {0.31, 0.60, 1.20, 1.00}, mass[4] = {0.45, 0.10, 0.20, 0.30}, rate[4] = {120, 250, 250, 1000};
  std::vector<EnvelopeCase> cases(4);
  std::vector<CaseMetrics> ms(4);
  for (std::size_t i = 0; i < 4; ++i) {
    cases[i].seed = i;
    cases[i].kind = "pushes";
    cases[i].scenario.duration = 10.0;
    cases[i].vehicle.cable_length = L[i];
    cases[i].vehicle.mass_payload = mass[i];
    cases[i].rate_hz = rate[i];
  }
  cases[3].payload_at_end = false;
  ms[0].diverged = true;
  ms[0].t_diverged = 5.0;
  ms[1].settling = 2.0;
  ms[3].has_swing = false;
  const std::string text = envelope_report(env, cases, {{"law", ms}});
  const auto has = [&text](const std::string& line) {
    EXPECT_NE(text.find(line), std::string::npos) << line << " not in:\n" << text;
  };
  has("| controller | 0.3-0.525 m | 0.525-0.75 m | 0.75-0.975 m | 0.975-1.2 m |\n");
  has("| law | 1/1, 0/0 | 0/1, 1/1 | 0/0, 0/0 | 0/2, 0/1 |\n");
  has("| controller | no payload | 0.05-0.2 kg | 0.2-0.35 kg | 0.35-0.5 kg |\n");
  has("| law | 0/1, 0/0 | 0/1, 1/1 | 0/1, 0/1 | 1/1, 0/0 |\n");
  has("| controller | 120 Hz | 250 Hz | 1000 Hz |\n");
  has("| law | 1/1, 0/0 | 0/2, 1/2 | 0/1, 0/0 |\n");
}

// The report says where the misses are by the swing's peak after the last disturbance (bins
// 0-5-10-20-30-45 deg and above), over the cases with a payload at the end that did not diverge,
// and lists the seeds that did not settle. Worked by hand:
//   seed 10: peak 3 deg, settled in 1 s          -> 0-5 deg, settled
//   seed 11: peak 5 deg (a bin's lower edge), 4 s -> 5-10 deg, not settled
//   seed 12: peak 50 deg, never settled           -> 45 deg and more, not settled
//   seed 13: peak 60 deg, diverged                -> left out
//   seed 14: peak 25 deg, no payload at the end   -> left out
//   seed 15: peak 25 deg, settled in exactly 3 s  -> 20-30 deg, settled
TEST(Envelope, TheReportSaysWhichSwingPeaksMissTheSettlingGoalAndTheirSeeds) {
  EnvelopeConfig env;
  std::vector<EnvelopeCase> cases(6);
  std::vector<CaseMetrics> ms(6);
  const double peak[6] = {3.0, 5.0, 50.0, 60.0, 25.0, 25.0}, settle[6] = {1.0, 4.0, NAN, NAN, NAN, 3.0};
  for (std::size_t i = 0; i < 6; ++i) {
    cases[i].seed = 10 + i;
    cases[i].kind = "pushes";
    cases[i].scenario.duration = 10.0;
    ms[i].peak_swing_deg = peak[i];
    ms[i].settling = settle[i];
  }
  ms[3].diverged = true;
  ms[3].t_diverged = 4.0;
  cases[4].payload_at_end = false;
  ms[4].has_swing = false;
  const std::string text = envelope_report(env, cases, {{"law", ms}});
  const auto count = [&text](const std::string& line) {
    std::size_t n = 0;
    for (auto at = text.find(line); at != std::string::npos; at = text.find(line, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("| controller | 0-5 deg | 5-10 deg | 10-20 deg | 20-30 deg | 30-45 deg | 45 deg and more |\n"), 2U)
      << text;
  EXPECT_EQ(count("| law | 1/1 | 0/1 | 0/0 | 1/1 | 0/0 | 0/1 |\n"), 1U) << text;
  EXPECT_EQ(count("| law | - | 11 | - | - | - | 12 |\n"), 1U) << text;
}

// The wind floor's equilibrium, by hand: m 0.1 kg, k 0.006 N s^2/m^2, air 4 m/s along +x: drag
// k |w| w = 0.096 N along +x beside the weight 0.980665 N, so the cable leans downwind by
// atan(0.096 / 0.980665) = atan(0.0978927) = 0.097582 rad (5.59 deg): alpha_x > 0 (payload offset +x), alpha_y 0;
// along +y it is alpha_y = asin(0.096 / hypot(0.096, 0.980665)) = 0.097582 rad. From rest, a step
// of the air is followed critically damped at w0 = sqrt(g / L) = 4.0428 rad/s (L 0.6 m):
// y(t) / y_eq = 1 - (1 + w0 t) exp(-w0 t), 0.9115 at t = 1 s, and never above y_eq.
TEST(WindFloor, HangsThePayloadAtItsDragAndWeightAndFollowsAChangeCriticallyDamped) {
  const WindFloor probe(0.1, 0.6, 0.006);
  EXPECT_NEAR(probe.equilibrium({4.0, 0.0, 0.0}).x(), 0.097582, 1e-6);
  EXPECT_NEAR(probe.equilibrium({4.0, 0.0, 0.0}).y(), 0.0, 1e-12);
  EXPECT_NEAR(probe.equilibrium({0.0, 4.0, 0.0}).x(), 0.0, 1e-12);
  EXPECT_NEAR(probe.equilibrium({0.0, 4.0, 0.0}).y(), 0.097582, 1e-6);
  EXPECT_NEAR(probe.equilibrium({-4.0, 0.0, 0.0}).x(), -0.097582, 1e-6);
  EXPECT_EQ(probe.equilibrium(Vector3d::Zero()), Vector2d::Zero());

  WindFloor f(0.1, 0.6, 0.006);
  EXPECT_EQ(f.step(0.001, Vector3d::Zero()), Vector2d::Zero());  // starts at rest
  const double y_eq = 0.097582, w0 = std::sqrt(9.80665 / 0.6);
  double y = 0.0, y_max = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    y = f.step(0.001, {4.0, 0.0, 0.0}).x();
    y_max = std::max(y_max, y);
    if (k == 1000) {
      EXPECT_NEAR(y / y_eq, 1.0 - (1.0 + w0) * std::exp(-w0), 2e-3);
    }
  }
  EXPECT_LE(y_max, y_eq + 1e-9);  // no overshoot
  EXPECT_NEAR(y, y_eq * (1.0 - (1.0 + 3.0 * w0) * std::exp(-3.0 * w0)), 1e-4);
  EXPECT_THROW(WindFloor(0.0, 0.6, 0.006), std::invalid_argument);
  EXPECT_THROW(WindFloor(0.1, 0.0, 0.006), std::invalid_argument);
  EXPECT_THROW(WindFloor(0.1, 0.6, -1.0), std::invalid_argument);
}

// The report counts the wind-bound cases (wind floor above 2 deg) apart and lists the seeds of
// the other misses. Worked by hand:
//   seed 20: floor 3.0 deg, never settled       -> wind-bound, not settled
//   seed 21: floor 1.0 deg, settled in 2 s      -> not wind-bound, settled
//   seed 22: floor 0.5 deg, settled in 5 s      -> not wind-bound, not settled: listed
//   seed 23: diverged                           -> left out
//   seed 24: floor 2.5 deg, settled in 1 s      -> wind-bound, settled
//   seed 25: floor 2.0 deg (not above), never   -> not wind-bound, not settled: listed
TEST(Envelope, TheReportCountsTheWindBoundCasesApartAndListsTheOtherMisses) {
  EnvelopeConfig env;
  std::vector<EnvelopeCase> cases(6);
  std::vector<CaseMetrics> ms(6);
  const double floor_deg[6] = {3.0, 1.0, 0.5, NAN, 2.5, 2.0}, settle[6] = {NAN, 2.0, 5.0, NAN, 1.0, NAN};
  for (std::size_t i = 0; i < 6; ++i) {
    cases[i].seed = 20 + i;
    cases[i].kind = "pushes";
    cases[i].scenario.duration = 10.0;
    ms[i].wind_floor_deg = floor_deg[i];
    ms[i].settling = settle[i];
  }
  ms[3].diverged = true;
  ms[3].t_diverged = 4.0;
  EXPECT_TRUE(wind_bound(ms[0]));
  EXPECT_FALSE(wind_bound(ms[5]));
  EXPECT_FALSE(wind_bound(ms[3]));  // NaN: no floor
  const std::string text = envelope_report(env, cases, {{"law", ms}});
  EXPECT_NE(text.find("| controller | wind-bound | not wind-bound | not wind-bound, not settled (seeds) |\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("| law | 1/2 | 1/3 | 22 25 |\n"), std::string::npos) << text;
  // When the two misses that are not wind-bound settle: 22 at 5 s (4-6 s), 25 never.
  EXPECT_NE(text.find("| controller | 3-4 s | 4-6 s | 6-10 s | 10 s and more | never |\n"), std::string::npos) << text;
  EXPECT_NE(text.find("| law | 0 | 1 | 0 | 0 | 1 |\n"), std::string::npos) << text;
}

// run_case measures the wind floor from the air the simulator flew: zero in still air, above
// the settled band for a light payload in strong turbulence, and the same for any controller
// (a property of the case, not of the flight).
TEST(Envelope, TheWindFloorIsTheCasesAirNotTheControllers) {
  auto env = config::load_file<EnvelopeConfig>(repo_file("config/envelope/eval.yaml"));
  env.classes = EnvelopeClasses{};
  env.classes.hover_empty = 0.0;
  env.classes.clasp = env.classes.unclasp = env.classes.gust = 0.0;  // pushes only
  env.classes.settle_window = 6.0;
  env.ranges.mocap_dropout = {0.0, 0.0};
  env.ranges.mocap_burst_probability = {0.0, 0.0};
  env.ranges.payload_mass = {0.06, 0.06};
  const sim::VehicleParams nominal;
  RunOptions run;
  run.root = ANTISWING_SOURCE_DIR;
  const auto lqr = config::load_file<control::ControllerConfig>(repo_file("config/controller/lqr.yaml"));
  const auto pid = config::load_file<control::ControllerConfig>(repo_file("config/controller/pid.yaml"));

  env.ranges.wind_speed = {0.0, 0.0};
  env.ranges.turbulence = {0.0, 0.0};
  const EnvelopeCase still = draw_case(env, nominal, 3);
  const CaseMetrics s = run_case(still, "lqr", lqr, run);
  ASSERT_FALSE(s.diverged) << s.reason << " " << still.summary;
  EXPECT_EQ(s.wind_floor_deg, 0.0);

  env.ranges.wind_speed = {5.0, 5.0};
  env.ranges.turbulence = {1.0, 1.0};
  const EnvelopeCase gusty = draw_case(env, nominal, 3);
  const CaseMetrics a = run_case(gusty, "lqr", lqr, run);
  const CaseMetrics b = run_case(gusty, "pid", pid, run);
  ASSERT_FALSE(a.diverged) << a.reason << " " << gusty.summary;
  ASSERT_FALSE(b.diverged) << b.reason << " " << gusty.summary;
  EXPECT_GT(a.wind_floor_deg, kSettleDeg);
  EXPECT_TRUE(wind_bound(a));
  EXPECT_EQ(a.wind_floor_deg, b.wind_floor_deg);
  EXPECT_NE(envelope_csv({gusty}, {{"lqr", {a}}}).find(fmt::format(",{:.2f}\n", a.wind_floor_deg)), std::string::npos);
}

// A diverged case's reason carries the failsafe's reasons, with commas and quotes: the CSV
// quotes that field (RFC 4180) so that every row keeps the header's columns.
TEST(Envelope, CsvQuotesAReasonWithCommasAndQuotes) {
  EnvelopeCase c;
  c.seed = 7;
  c.kind = "pushes";
  CaseMetrics m;
  m.diverged = true;
  m.t_diverged = 1.5;
  m.reason = "ground (z < 0) after a failsafe landing: mixer FAILSAFE (a, \"b\")";
  const std::string csv = envelope_csv({c}, {{"anti_swing", {m}}});
  const std::string header = csv.substr(0, csv.find('\n'));
  const std::string row = csv.substr(header.size() + 1);
  EXPECT_NE(row.find(",\"ground (z < 0) after a failsafe landing: mixer FAILSAFE (a, \"\"b\"\")\","), std::string::npos)
      << row;
  // Commas outside quotes: as many as the header's.
  int commas = 0;
  bool quoted = false;
  for (char ch : row) {
    if (ch == '"') quoted = !quoted;
    if (ch == ',' && !quoted) ++commas;
  }
  EXPECT_EQ(commas, static_cast<int>(std::count(header.begin(), header.end(), ',')));
  // A plain reason stays unquoted.
  m.reason = "tilt > 90 deg";
  EXPECT_NE(envelope_csv({c}, {{"anti_swing", {m}}}).find(",tilt > 90 deg,"), std::string::npos);
}

TEST(Envelope, OneCaseFliesAndDivergenceIsPenalised) {
  auto env = config::load_file<EnvelopeConfig>(repo_file("config/envelope/eval.yaml"));
  env.classes = EnvelopeClasses{};
  env.classes.hover_empty = 0.0;
  env.classes.clasp = env.classes.unclasp = env.classes.gust = 0.0;  // pushes only
  env.classes.settle_window = 4.0;
  const sim::VehicleParams nominal;
  // Without mocap dropouts: this test is about run_case and the cost (the dropouts are the
  // estimator's, GraphFlight.EvalEnvelopeCase42ChainedMocapBurstsAreFlownThroughValid).
  env.ranges.mocap_dropout = {0.0, 0.0};
  env.ranges.mocap_burst_probability = {0.0, 0.0};
  const EnvelopeCase c = draw_case(env, nominal, 3);
  ASSERT_EQ(c.kind, "pushes");
  const auto cfg = config::load_file<control::ControllerConfig>(repo_file("config/controller/lqr.yaml"));
  RunOptions run;
  run.root = ANTISWING_SOURCE_DIR;  // the graph and its configs, wherever CTest runs the test
  const CaseMetrics m = run_case(c, "lqr", cfg, run);
  EXPECT_FALSE(m.diverged) << m.reason << " " << c.summary;
  EXPECT_GT(m.peak_swing_deg, 0.0);
  const double cost = case_cost(m, c);
  EXPECT_LT(cost, 200.0);
  // Effort (a chattering attitude loop) costs 1 per 50 rad/s.
  CaseMetrics busy = m;
  busy.effort += 100.0;
  EXPECT_NEAR(case_cost(busy, c), cost + 2.0, 1e-9);
  CaseMetrics bad = m;
  bad.diverged = true;
  bad.t_diverged = 0.0;
  EXPECT_DOUBLE_EQ(case_cost(bad, c), 300.0);
}

}  // namespace
}  // namespace antiswing::tools
