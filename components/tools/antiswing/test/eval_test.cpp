#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/config/yaml_writer.hpp"
#include "antiswing/math/rotation.hpp"
#include "antiswing/recording/flight_plot.hpp"
#include "antiswing/recording/mcap.hpp"
#include "antiswing/simulator/simulation.hpp"
#include "antiswing/tools/cost.hpp"
#include "antiswing/tools/envelope.hpp"
#include "antiswing/tools/graph_flight.hpp"
#include "antiswing/tools/metrics.hpp"
#include "antiswing/tools/report.hpp"
#include "antiswing/tools/tune.hpp"

namespace antiswing::tools {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = ANTISWING_SOURCE_DIR;

sim::Scenario scenario() { return config::load_file<sim::Scenario>(kRoot / "config/scenarios/hover_push_wind.yaml"); }
sim::VehicleParams vehicle() { return config::load_file<sim::VehicleParams>(kRoot / "config/vehicle/q450.yaml"); }
control::ControllerConfig controller(const std::string& file) {
  return config::load_file<control::ControllerConfig>(kRoot / "config/controller" / file);
}

std::string slurp(const fs::path& p) {
  std::ifstream is(p);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

/// Runs the tool with `args` (a shell fragment), stdout and stderr to files; its exit code.
int run_tool(const std::string& args, const fs::path& out, const fs::path& err) {
  const std::string cmd =
      std::string(ANTISWING_TOOL) + " " + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Run options that fly the repository's graph (deploy/graphs/sim.yaml).
RunOptions in_repo() {
  RunOptions ro;
  ro.root = kRoot;
  return ro;
}

std::string root_arg() { return "--root '" + kRoot.string() + "'"; }

/// vehicle/state's validity over a flight: valid at some point, and how many samples were not
/// valid after the first valid one.
struct Validity {
  bool was_valid = false;
  int invalid_after_valid = 0;
};

/// Flies `f` to its end, asserting no divergence at any step; `each_step` runs after every step
/// (to poll the caller's own subscribers).
template <class EachStep>
Validity fly_watching_validity(GraphFlight& f, const EachStep& each_step) {
  Validity v;
  auto state = f.graph().bus().subscriber(bus::topics::kVehicleState);
  state.on_sample([&](const msg::VehicleState& s) {
    if (s.valid()) v.was_valid = true;
    if (v.was_valid && !s.valid()) ++v.invalid_after_valid;
  });
  while (!f.done()) {
    f.step();
    state.poll();
    each_step();
    const std::string diverged = divergence_reason(f.truth());
    EXPECT_EQ(diverged, "") << "t = " << f.time() << ": " << f.failsafe_reason();
    if (!diverged.empty()) break;
  }
  return v;
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("antiswing_eval_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// `antiswing eval --envelope config/envelope/eval_short.yaml ARGS --no-plots --out OUT`, its
  /// output in dir_/out.txt; returns std::system's status.
  int short_envelope_eval(const std::string& args, const fs::path& out) const {
    const std::string cmd = std::string(ANTISWING_TOOL) + " --root '" + kRoot.string() +
                            "' --log-level error eval --envelope config/envelope/eval_short.yaml " + args +
                            " --no-plots --out '" + out.string() + "' > '" + (dir_ / "out.txt").string() + "' 2>&1";
    return std::system(cmd.c_str());
  }
  fs::path dir_;
};

TEST(GraphFlight, AdaptiveGainsBoundedOver60s) {
  // (2.21) and kappa_hat_i >= 0 in a 60 s flight of the composed graph with pushes and wind, with
  // the shipped gains (the tune_init start point falls on the composed graph: the monitor's
  // FAILSAFE and the mixer's descent take it to the ground).
  RunOptions ro = in_repo();
  ro.duration = 60.0;
  const RunResult r = run_closed_loop(vehicle(), scenario(), "anti_swing", controller("anti_swing.yaml"), 5, ro);
  ASSERT_FALSE(r.metrics.diverged) << r.metrics.divergence_reason;
  ASSERT_GT(r.trace.size(), 5000u);
  for (const auto& row : r.trace) {
    ASSERT_GT(row.gamma, 0.0) << row.t;
    ASSERT_LE(row.gamma, 0.1) << row.t;
    ASSERT_GE(row.kappa0, 0.0) << row.t;
    ASSERT_TRUE(std::isfinite(row.kappa0));
    ASSERT_LT(row.kappa0, 1000.0);
  }
}

TEST(GraphFlight, TheCableLengthEstimateFindsTheCableFromTheEstimatedState) {
  // The swing schedule's estimate (2.6''') in the composed graph: the law sees the estimator's
  // state and the pot's filtered swing, not the truth. hover_push_wind (one push on the payload,
  // wind) on a 0.3 m and a 1.2 m cable, the estimate starting at the nominal 0.6 m: it ends
  // within 10 % of the cable flown (measured: 0.283 and 1.145 m, 5 % low).
  for (const double L : {0.3, 1.2}) {
    sim::VehicleParams v = vehicle();
    v.cable_length = L;
    GraphFlight f(v, scenario(), "anti_swing", controller("anti_swing.yaml"), 1, 0.0, in_repo());
    while (!f.done()) {
      f.step();
      ASSERT_EQ(divergence_reason(f.truth()), "") << "L " << L << ", t = " << f.time();
    }
    EXPECT_NEAR(f.controller_status().cable_length, L, 0.1 * L) << "L " << L;
  }
}

TEST(GraphFlight, EvalEnvelopeCase42ChainedMocapBurstsAreFlownThroughValid) {
  // The reproduction of one draw of config/envelope/eval.yaml: case 42 (seed 42), a 60 s hover
  // without payload in 4.5 m/s wind whose mocap loses the body for 0.47 s at 56.4 s (two
  // dropout bursts back to back). With the former fixed 0.3 s pose timeout the estimator
  // declared vehicle/state not valid there, the monitor failed safe and the mixer landed.
  // Now the estimator dead-reckons through it (docs/estimator.md, "Validity").
  const auto env = config::load_file<EnvelopeConfig>(kRoot / "config/envelope/eval.yaml");
  const EnvelopeCase c = draw_case(env, vehicle(), 42);
  ASSERT_EQ(c.seed, 42u);
  ASSERT_EQ(c.kind, "hover_empty");
  GraphFlight f(c.vehicle, c.scenario, "lqr", controller("lqr.yaml"), c.seed, c.rate_hz, in_repo());
  auto pose = f.graph().bus().subscriber(bus::topics::kMocapPose);
  std::optional<std::uint64_t> last_tracked;
  std::uint64_t longest_gap_ns = 0;
  pose.on_sample([&](const msg::MocapPose& p) {
    if (!p.tracking_valid()) return;
    if (last_tracked) longest_gap_ns = std::max(longest_gap_ns, p.timestamp_sample() - *last_tracked);
    last_tracked = p.timestamp_sample();
  });
  const Validity v = fly_watching_validity(f, [&] { pose.poll(); });
  ASSERT_FALSE(HasFailure());
  EXPECT_GT(f.time(), 59.9);
  EXPECT_GT(longest_gap_ns, 450'000'000u);  // the draw still holds the chained bursts
  EXPECT_TRUE(v.was_valid);
  EXPECT_EQ(v.invalid_after_valid, 0);
  EXPECT_EQ(f.failsafe_reason(), "");
  EXPECT_EQ(f.graph().estimator()->core().stats().pose_lost_resets, 0u);
}

TEST(GraphFlight, EvalEnvelopeCase158APushOnALightPayloadKeepsTheStateValid) {
  // Case 158 of config/envelope/eval.yaml: a push on a 0.08 kg payload on 0.40 m at 120 Hz,
  // 8 ms of swing latency. The push kicks the swing rate beyond what the estimator's pendulum
  // model lets it follow, so the swing is gated; 10 gated samples of the ~133 Hz stream took
  // longer than swing_timeout_s, vehicle/state turned invalid, the monitor failed safe and the
  // mixer's descent landed every controller. Now the gated run re-initialises the swing filter
  // at half the timeout, at the run's own rate (docs/estimator.md, "Validity").
  const auto env = config::load_file<EnvelopeConfig>(kRoot / "config/envelope/eval.yaml");
  const EnvelopeCase c = draw_case(env, vehicle(), 158);
  ASSERT_EQ(c.seed, 158u);
  ASSERT_EQ(c.kind, "pushes");
  ASSERT_LT(c.vehicle.mass_payload, 0.1);  // the draw is still the light payload
  GraphFlight f(c.vehicle, c.scenario, "lqr", controller("lqr.yaml"), c.seed, c.rate_hz, in_repo());
  const Validity v = fly_watching_validity(f, [] {});
  ASSERT_FALSE(HasFailure());
  EXPECT_TRUE(v.was_valid);
  EXPECT_EQ(v.invalid_after_valid, 0);
  EXPECT_EQ(f.failsafe_reason(), "");
  EXPECT_GE(f.graph().estimator()->core().stats().swing_resets, 1u);  // the push was outside the gate
}

TEST(GraphFlight, ThesisVerbatimIsNeverArmed) {
  // Without gravity compensation the thesis law's wrench is absurd from the start: the
  // controller node does not publish it, the monitor sees control/wrench stale and holds
  // FAILSAFE, so the operator never gets NOMINAL and the vehicle stays on the stand.
  RunOptions ro = in_repo();
  ro.duration = 5.0;
  ro.arm_timeout_s = 6.0;
  const RunResult r =
      run_closed_loop(vehicle(), scenario(), "anti_swing_thesis", controller("anti_swing_thesis.yaml"), 0, ro);
  EXPECT_TRUE(r.metrics.diverged);
  EXPECT_EQ(r.metrics.divergence_reason.rfind("not armed within the arm timeout (safety state 2", 0), 0u)
      << r.metrics.divergence_reason;
}

TEST(GraphFlight, SameSeedSameResult) {
  RunOptions ro = in_repo();
  ro.duration = 3.0;
  const auto cfg = controller("tune_init/pid.yaml");
  const auto a = run_closed_loop(vehicle(), scenario(), "pid", cfg, 7, ro);
  const auto b = run_closed_loop(vehicle(), scenario(), "pid", cfg, 7, ro);
  ASSERT_FALSE(a.metrics.diverged) << a.metrics.divergence_reason;
  // Bit-identical: every metric and every trace row.
  EXPECT_EQ(a.metrics.rms_pos, b.metrics.rms_pos);
  EXPECT_EQ(a.metrics.rms_att_deg, b.metrics.rms_att_deg);
  EXPECT_EQ(a.metrics.rms_swing_deg, b.metrics.rms_swing_deg);
  EXPECT_EQ(a.metrics.effort, b.metrics.effort);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_EQ(a.trace[i].e_p, b.trace[i].e_p) << i;
    ASSERT_EQ(a.trace[i].swing_deg, b.trace[i].swing_deg) << i;
    ASSERT_EQ(a.trace[i].u1, b.trace[i].u1) << i;
  }
  // Another seed is another flight (the seed reaches the composed graph's simulator).
  const auto c = run_closed_loop(vehicle(), scenario(), "pid", cfg, 8, ro);
  EXPECT_NE(a.metrics.rms_pos, c.metrics.rms_pos);
}

TEST_F(TempDir, YamlWriterRoundTrips) {
  control::ControllerConfig c = controller("tune_init/anti_swing.yaml");
  c.anti_swing.lambda[2] = 2.345678901;
  {
    std::ofstream os(dir_ / "c.yaml");
    config::write_yaml(os, c);
  }
  const auto back = config::load_file<control::ControllerConfig>(dir_ / "c.yaml");
  EXPECT_EQ(back.type, c.type);
  EXPECT_DOUBLE_EQ(back.anti_swing.lambda[2], 2.345678901);
  EXPECT_EQ(back.anti_swing.b_hat_reading, control::BHatReading::kNominalInertia);
  EXPECT_EQ(back.anti_swing.swing_sign, -1.0);
}

TEST(ControllerSettings, NoGammaIsAntiSwingWithOneKeyChanged) {
  control::ControllerConfig a = controller("anti_swing.yaml");
  control::ControllerConfig b = controller("anti_swing_no_gamma.yaml");
  ASSERT_TRUE(a.anti_swing.use_gamma);
  ASSERT_FALSE(b.anti_swing.use_gamma);
  b.anti_swing.use_gamma = true;
  std::ostringstream wa, wb;
  config::write_yaml(wa, a);
  config::write_yaml(wb, b);
  EXPECT_EQ(wa.str(), wb.str());
}

TEST_F(TempDir, MarginsPrintsEveryLoopAndRefusesSettingsItCannotLinearise) {
  int rc =
      run_tool(root_arg() + " margins --controller anti_swing_linear --envelope config/envelope/margins_nominal.yaml",
               dir_ / "out.txt", dir_ / "err.txt");
  ASSERT_EQ(rc, 0) << slurp(dir_ / "err.txt");
  const std::string out = slurp(dir_ / "out.txt");
  for (const char* row : {"| lateral x |", "| lateral y |", "| vertical |", "| yaw |", "| 120 Hz | 250 Hz | 1000 Hz |",
                          "| swing share |", "| lateral x, swing share |"})
    EXPECT_NE(out.find(row), std::string::npos) << row << "\n" << out;
  // anti_swing_linear has a swing schedule: its lateral rows once per cable (4 by default)
  for (const char* row : {"| x at L 0.30 m |", "| y at L 0.30 m |", "| x at L 1.20 m |", "| y at L 1.20 m |"})
    EXPECT_NE(out.find(row), std::string::npos) << row << "\n" << out;
  // a setting without one: x and y once
  rc = run_tool(
      root_arg() + " margins --controller checks/as_fixed_swing --envelope config/envelope/margins_nominal.yaml",
      dir_ / "out.txt", dir_ / "err.txt");
  ASSERT_EQ(rc, 0) << slurp(dir_ / "err.txt");
  const std::string fixed = slurp(dir_ / "out.txt");
  EXPECT_NE(fixed.find("| x |"), std::string::npos) << fixed;
  EXPECT_EQ(fixed.find("| x at L"), std::string::npos) << fixed;
  // the printed law (attitude rows, no inner PD) and another law: one line, exit 2
  rc = run_tool(root_arg() + " margins --controller anti_swing_thesis", dir_ / "out.txt", dir_ / "err.txt");
  EXPECT_EQ(rc, 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("anti_swing_thesis.yaml: anti_swing.attitude_loop"), std::string::npos)
      << slurp(dir_ / "err.txt");
  rc = run_tool(root_arg() + " margins --controller pid", dir_ / "out.txt", dir_ / "err.txt");
  EXPECT_EQ(rc, 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("pid.yaml: type: pid"), std::string::npos) << slurp(dir_ / "err.txt");
}

TEST_F(TempDir, ScheduleSearchPrintsTheRowsAndRefusesSettingsWithoutASchedule) {
  int rc =
      run_tool(root_arg() + " schedule-search --controller anti_swing --cable 0.6 --cable 0.9 --plants 2 --budget 8",
               dir_ / "out.txt", dir_ / "err.txt");
  ASSERT_EQ(rc, 0) << slurp(dir_ / "err.txt");
  const std::string out = slurp(dir_ / "out.txt");
  for (const char* row : {"| 0.60 start |", "| 0.60 found |", "| 0.90 start |", "| 0.90 found |", "swing_schedule:\n",
                          "  cable: [0.6, 0.9]\n", "  upsilon_u: [", "  gamma_u: [", "  lambda: [", "  gamma_a: ["})
    EXPECT_NE(out.find(row), std::string::npos) << row << "\n" << out;
  // no schedule and no --cable: one line naming the key, exit 2; a setting margins refuses: the same
  rc = run_tool(root_arg() + " schedule-search --controller checks/as_fixed_swing", dir_ / "out.txt", dir_ / "err.txt");
  EXPECT_EQ(rc, 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("as_fixed_swing.yaml: anti_swing.swing_schedule.cable"), std::string::npos)
      << slurp(dir_ / "err.txt");
  rc = run_tool(root_arg() + " schedule-search --controller pid --cable 0.6", dir_ / "out.txt", dir_ / "err.txt");
  EXPECT_EQ(rc, 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("pid.yaml: type: pid"), std::string::npos) << slurp(dir_ / "err.txt");
}

TEST_F(TempDir, TuningAntiSwingWritesTheAblationAsABaseFile) {
  const int rc = run_tool(root_arg() + " tune --controller anti_swing --budget 1 --seeds 1 --out '" +
                              (dir_ / "anti_swing.yaml").string() + "'",
                          dir_ / "out.txt", dir_ / "err.txt");
  ASSERT_EQ(rc, 0) << slurp(dir_ / "err.txt");
  const std::string text = slurp(dir_ / "anti_swing_no_gamma.yaml");
  EXPECT_NE(text.find("base: anti_swing.yaml\n"), std::string::npos) << text;
  const auto tuned = config::load_file<control::ControllerConfig>(dir_ / "anti_swing.yaml");
  const auto ablation = config::load_file<control::ControllerConfig>(dir_ / "anti_swing_no_gamma.yaml");
  EXPECT_FALSE(ablation.anti_swing.use_gamma);
  EXPECT_EQ(ablation.anti_swing.lambda, tuned.anti_swing.lambda);
  EXPECT_EQ(ablation.rate_hz, tuned.rate_hz);
}

TEST_F(TempDir, TuneCreatesTheOutputDirectoryAndRefusesAnUnwritableOneBeforeRunning) {
  // --out in a directory that does not exist yet: created, and the files land there.
  const fs::path nested = dir_ / "new" / "dir" / "anti_swing.yaml";
  int rc = run_tool(root_arg() + " tune --controller anti_swing --budget 1 --seeds 1 --out '" + nested.string() + "'",
                    dir_ / "out.txt", dir_ / "err.txt");
  ASSERT_EQ(rc, 0) << slurp(dir_ / "err.txt");
  EXPECT_TRUE(fs::exists(nested));
  EXPECT_TRUE(fs::exists(nested.parent_path() / "anti_swing_no_gamma.yaml"));
  // A path under a regular file can never be created: one line, exit 2, no tuning run.
  { std::ofstream(dir_ / "plain") << "x"; }
  rc = run_tool(root_arg() + " tune --controller anti_swing --budget 1 --seeds 1 --out '" +
                    (dir_ / "plain" / "anti_swing.yaml").string() + "'",
                dir_ / "out2.txt", dir_ / "err2.txt");
  EXPECT_EQ(rc, 2);
  const std::string err = slurp(dir_ / "err2.txt");
  EXPECT_NE(err.find("--out: value '"), std::string::npos) << err;
  EXPECT_EQ(slurp(dir_ / "out2.txt").find("evaluations"), std::string::npos);
}

TEST(Tune, CostIsTheDocumentedWeightedSum) {
  Metrics m;
  m.rms_pos = {0.03, 0.04, 0.0};    // 0.05 m -> 1
  m.rms_att_deg = {3.0, 4.0, 0.0};  // 5 deg -> 1
  m.rms_swing_deg = {0.0, 10.0};    // 10 deg -> 2
  m.residual_swing_deg = 3.0;       // -> 1.5
  EXPECT_NEAR(tuning_cost(m, 12.0), 1.0 + 1.0 + 2.0 + 1.5, 1e-12);
  m.diverged = true;
  m.t_diverged = 3.0;
  EXPECT_NEAR(tuning_cost(m, 12.0), 5.5 + 100.0 + 75.0, 1e-12);
}

TEST(Tune, KnobBoundsBracketTheStart) {
  for (const char* f : {"tune_init/anti_swing.yaml", "tune_init/adaptive_baseline.yaml", "tune_init/pid.yaml"}) {
    const auto init = controller(f);
    const auto knobs = knobs_for(init);
    EXPECT_GE(knobs.size(), 8u) << f;
    for (const Knob& k : knobs) {
      EXPECT_LT(k.lo, k.hi) << f << " " << k.name;
      EXPECT_LE(k.lo, k.get(init)) << f << " " << k.name;
      EXPECT_GE(k.hi, k.get(init)) << f << " " << k.name;
      if (k.log) {
        EXPECT_GT(k.lo, 0.0) << f << " " << k.name;
      }
    }
  }
}

// A scheduled start (the shipped anti_swing) reads the swing gains and, with its lateral
// columns, the x, y rows of lambda and gamma_a from the table: a search over the fixed values
// would move nothing, so they are no knobs; without the lateral columns lambda.xy, gamma_a.xy
// are searched again, and without a table all four.
TEST(Tune, AScheduledStartHasNoKnobsForTheGainsItsTableReplaces) {
  auto names = [](const std::vector<Knob>& ks) {
    std::set<std::string> n;
    for (const Knob& k : ks) n.insert(k.name);
    return n;
  };
  auto init = controller("anti_swing.yaml");
  ASSERT_FALSE(init.anti_swing.swing_schedule.lambda.empty());
  const auto full = names(knobs_for(init));
  for (const char* n : {"upsilon_u", "gamma_u", "lambda.xy", "gamma_a.xy"}) EXPECT_FALSE(full.count(n)) << n;
  EXPECT_TRUE(full.count("lambda.z"));
  EXPECT_TRUE(full.count("attitude.kp.roll_pitch"));
  init.anti_swing.swing_schedule.lambda.clear();
  init.anti_swing.swing_schedule.gamma_a.clear();
  const auto swing_only = names(knobs_for(init));
  EXPECT_TRUE(swing_only.count("lambda.xy") && swing_only.count("gamma_a.xy"));
  EXPECT_FALSE(swing_only.count("upsilon_u") || swing_only.count("gamma_u"));
  init.anti_swing.swing_schedule = {};
  const auto fixed = names(knobs_for(init));
  EXPECT_TRUE(fixed.count("upsilon_u") && fixed.count("gamma_u"));
}

TEST(Tune, InnerAttitudeLoopTunesTheInnerPdInsteadOfTheLawsAttitudeRows) {
  auto names = [](const std::vector<Knob>& ks) {
    std::set<std::string> n;
    for (const Knob& k : ks) n.insert(k.name);
    return n;
  };
  auto init = controller("tune_init/anti_swing.yaml");
  init.anti_swing.attitude_loop = control::AttitudeLoop::kInnerPd;
  const auto inner = names(knobs_for(init));
  init.anti_swing.attitude_loop = control::AttitudeLoop::kThesisRows;
  init.anti_swing.gamma_u = {0.05, 0.05};  // the printed rows: a log knob, so it must start > 0
  const auto rows = names(knobs_for(init));
  for (const char* n : {"attitude.kp.roll_pitch", "attitude.kd.roll_pitch"}) {
    EXPECT_TRUE(inner.count(n)) << n;
    EXPECT_FALSE(rows.count(n)) << n;
  }
  for (const char* n : {"lambda.roll_pitch", "gamma_a.roll_pitch", "upsilon_a.roll_pitch", "lambda.yaw"}) {
    EXPECT_FALSE(inner.count(n)) << n;
    EXPECT_TRUE(rows.count(n)) << n;
  }
  EXPECT_TRUE(inner.count("gamma_u") && inner.count("upsilon_u") && inner.count("lambda.xy"));
  // (2.6'): with the inner loop Gamma_u is searched over both signs (linear), else log and > 0.
  for (const auto loop : {control::AttitudeLoop::kInnerPd, control::AttitudeLoop::kThesisRows}) {
    init.anti_swing.attitude_loop = loop;
    for (const Knob& k : knobs_for(init)) {
      if (k.name != "gamma_u") continue;
      const bool in = loop == control::AttitudeLoop::kInnerPd;
      EXPECT_EQ(k.log, !in);
      EXPECT_EQ(k.lo < 0.0, in) << k.lo;
      control::ControllerConfig c = init;
      k.set(c, -0.02);
      EXPECT_EQ(c.anti_swing.gamma_u, (std::array<double, 2>{-0.02, -0.02}));
    }
  }
}

TEST(Tune, RhoMaxIsAKnobOnlyWhenTheStartBoundsRho) {
  auto has = [](const std::vector<Knob>& ks, const std::string& n) {
    for (const Knob& k : ks)
      if (k.name == n) return true;
    return false;
  };
  auto init = controller("tune_init/anti_swing.yaml");
  ASSERT_GT(init.anti_swing.rho_max, 0.0);
  const auto ks = knobs_for(init);
  EXPECT_TRUE(has(ks, "rho_max"));
  for (const Knob& k : ks) {
    if (k.name != "rho_max") continue;
    control::ControllerConfig c = init;
    k.set(c, 0.3);
    EXPECT_DOUBLE_EQ(c.anti_swing.rho_max, 0.3);
  }
  init.anti_swing.rho_max = 0.0;  // unbounded (printed law): not searched
  EXPECT_FALSE(has(knobs_for(init), "rho_max"));
}

TEST(Tune, NeverWorseThanTheStartAndUsesTheBudget) {
  sim::Scenario s = config::load_file<sim::Scenario>(kRoot / "config/scenarios/tune_push.yaml");
  s.duration = 2.5;
  TuneOptions opt;
  opt.run = in_repo();
  opt.budget = 4;
  opt.seeds = {10001};
  const auto init = controller("tune_init/pid.yaml");
  const TuneResult r = tune(vehicle(), s, "pid", init, opt);
  EXPECT_EQ(r.evaluations, 4);
  EXPECT_LE(r.best_cost, r.initial_cost);
  EXPECT_NEAR(r.best_cost, evaluate_cost(vehicle(), s, "pid", r.best, opt), 1e-12);
}

TEST(Tune, CostOverSeveralRatesIsTheMeanOverRatesAndSeeds) {
  sim::Scenario s = config::load_file<sim::Scenario>(kRoot / "config/scenarios/tune_push.yaml");
  s.duration = 2.5;
  const auto init = controller("tune_init/pid.yaml");
  TuneOptions one;
  one.run = in_repo();
  one.seeds = {10001, 10002};
  one.run.controller_rate_hz = 250.0;
  TuneOptions other = one;
  other.run.controller_rate_hz = 100.0;
  TuneOptions both = one;
  both.also_rates_hz = {100.0};
  const double c250 = evaluate_cost(vehicle(), s, "pid", init, one);
  const double c100 = evaluate_cost(vehicle(), s, "pid", init, other);
  ASSERT_NE(c250, c100);  // the rate matters, so the mean below is not trivially equal
  EXPECT_NEAR(evaluate_cost(vehicle(), s, "pid", init, both), 0.5 * (c250 + c100), 1e-12);
}

TEST_F(TempDir, TuneWritesTheRatesItTunedAt) {
  // Start point at 250 Hz (its rate_hz), tuned with --rate 300 --also-rate 200: the file says
  // rate_hz 300 (the rate it was tuned at, not the start point's) and its header names both.
  const std::string cmd = std::string(ANTISWING_TOOL) + " --root '" + kRoot.string() +
                          "' tune --controller pid --scenario config/scenarios/tune_push.yaml"
                          " --from config/controller/tune_init/pid.yaml --budget 2 --seeds 1"
                          " --rate 300 --also-rate 200 --out '" +
                          (dir_ / "pid.yaml").string() + "' > '" + (dir_ / "out.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir_ / "out.txt");
  const auto tuned = config::load_file<control::ControllerConfig>(dir_ / "pid.yaml");
  ASSERT_EQ(controller("tune_init/pid.yaml").rate_hz, 250.0);
  EXPECT_EQ(tuned.rate_hz, 300.0);
  const std::string text = slurp(dir_ / "pid.yaml");
  EXPECT_NE(text.find("--rate 300 --also-rate 200"), std::string::npos) << text;
  EXPECT_NE(text.find("controller rate 300 Hz and 200 Hz"), std::string::npos) << text;
}

// With --envelope, --traces and --mcap write every case's trace and bus traffic (they were a
// scenario eval's only); the figures are those of the same run without them.
TEST_F(TempDir, EnvelopeEvalWritesEachCasesTraceAndMcapOnRequest) {
  const auto run = [this](const std::string& extra, const fs::path& out) {
    return short_envelope_eval("--cases 1 --controller pid" + extra, out);
  };
  ASSERT_EQ(run(" --traces --mcap", dir_ / "with"), 0) << slurp(dir_ / "out.txt");
  ASSERT_EQ(run("", dir_ / "without"), 0) << slurp(dir_ / "out.txt");
  EXPECT_EQ(slurp(dir_ / "with" / "envelope.csv"), slurp(dir_ / "without" / "envelope.csv"));
  const auto env = config::load_file<EnvelopeConfig>(kRoot / "config/envelope/eval_short.yaml");
  const EnvelopeCase c = draw_case(env, sim::VehicleParams{}, 0);
  const std::string stem = "case_" + std::to_string(c.seed);
  std::istringstream trace(slurp(dir_ / "with" / "pid" / (stem + ".csv")));
  std::string line;
  std::getline(trace, line);
  EXPECT_EQ(line.rfind("t,ex,ey,ez,", 0), 0u) << line;
  int rows = 0;
  while (std::getline(trace, line)) ++rows;
  EXPECT_NEAR(rows, 100.0 * c.scenario.duration, 2.0) << "100 Hz over the case";
  EXPECT_GT(fs::file_size(dir_ / "with" / "mcap" / "pid" / (stem + ".mcap")), 1000u);
  EXPECT_FALSE(fs::exists(dir_ / "without" / "pid"));
  // A scenario eval always writes its traces: --traces there is a usage error.
  const std::string bad = std::string(ANTISWING_TOOL) + " eval --scenario config/scenarios/hover_push_wind.yaml" +
                          " --controller pid --traces > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
}

// --jobs flies several cases at once; every figure, trace and table is the one of --jobs 1.
TEST_F(TempDir, EnvelopeEvalGivesTheSameFiguresForAnyNumberOfJobs) {
  const auto run = [this](const std::string& jobs, const fs::path& out) {
    return short_envelope_eval("--cases 3 --controller pid --controller anti_swing --traces --jobs " + jobs, out);
  };
  ASSERT_EQ(run("1", dir_ / "one"), 0) << slurp(dir_ / "out.txt");
  ASSERT_EQ(run("3", dir_ / "three"), 0) << slurp(dir_ / "out.txt");
  const std::string csv = slurp(dir_ / "one" / "envelope.csv");
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 6);
  EXPECT_EQ(csv, slurp(dir_ / "three" / "envelope.csv"));
  EXPECT_EQ(slurp(dir_ / "one" / "envelope.md"), slurp(dir_ / "three" / "envelope.md"));
  const auto env = config::load_file<EnvelopeConfig>(kRoot / "config/envelope/eval_short.yaml");
  for (int k = 0; k < 3; ++k) {
    const std::string f = "case_" + std::to_string(draw_case(env, sim::VehicleParams{}, k).seed) + ".csv";
    EXPECT_EQ(slurp(dir_ / "one" / "anti_swing" / f), slurp(dir_ / "three" / "anti_swing" / f)) << f;
  }
}

TEST_F(TempDir, EvalWritesTableJsonCsvAndPlots) {
  const std::string cmd = std::string(ANTISWING_TOOL) + " --root '" + kRoot.string() +
                          "' eval --scenario config/scenarios/hover_push_wind.yaml --duration 4 --seeds 2"
                          " --controller pid --controller anti_swing_thesis --format json --out '" +
                          dir_.string() + "' > '" + (dir_ / "stdout.json").string() + "' 2> '" +
                          (dir_ / "stderr.txt").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir_ / "stderr.txt");
  const std::string text = slurp(dir_ / "stdout.json");
  EXPECT_EQ(text, slurp(dir_ / "results.json"));
  const auto json = nlohmann::json::parse(text);
  EXPECT_EQ(json["scenario"], "hover_push_wind");
  EXPECT_EQ(json["seeds"], 2);
  EXPECT_EQ(json["first_seed"], 0);
  ASSERT_EQ(json["controllers"].size(), 2u);
  const auto& pid = json["controllers"][0];
  const auto& thesis = json["controllers"][1];
  EXPECT_EQ(pid["name"], "pid");
  EXPECT_EQ(pid["runs"], 2);
  EXPECT_EQ(thesis["name"], "anti_swing_thesis");
  EXPECT_EQ(thesis["runs"], 2);
  EXPECT_TRUE(pid["rms"]["alpha_y_deg"]["mean"].is_number());
  EXPECT_EQ(pid["rms"]["alpha_y_deg"]["n"], 2);
  EXPECT_TRUE(pid["residual_swing_deg"]["mean"].is_number());
  EXPECT_TRUE(pid.contains("settling_time_s"));
  // summary.csv: header + 4 runs; its diverged column agrees with the JSON.
  std::istringstream summary(slurp(dir_ / "summary.csv"));
  std::string line;
  std::getline(summary, line);
  EXPECT_EQ(line.rfind("controller,seed,diverged", 0), 0u);
  int rows = 0, thesis_diverged = 0;
  while (std::getline(summary, line)) {
    ++rows;
    if (line.rfind("anti_swing_thesis,", 0) == 0) thesis_diverged += line.substr(line.find(',', 18) + 1, 1) == "1";
  }
  EXPECT_EQ(rows, 4);
  EXPECT_EQ(thesis["diverged"], thesis_diverged);
  if (thesis_diverged == 2) {
    EXPECT_TRUE(thesis["rms"]["x_m"]["mean"].is_null());  // no run left: null, not NaN
  }
  // Per-run CSV at 100 Hz over 4 s.
  std::istringstream trace(slurp(dir_ / "pid" / "seed_0.csv"));
  int n = 0;
  while (std::getline(trace, line)) ++n;
  EXPECT_GE(n, 400);
  EXPECT_LE(n, 402);
  EXPECT_TRUE(fs::exists(dir_ / "table.md"));
  EXPECT_TRUE(fs::exists(dir_ / "plots.gp"));
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    for (const char* png : {"position_error.png", "attitude_error.png", "swing_angles.png"})
      EXPECT_GT(fs::file_size(dir_ / png), 1000u) << png;
  } else {
    EXPECT_NE(slurp(dir_ / "stderr.txt").find("gnuplot not found"), std::string::npos);
  }
}

TEST_F(TempDir, PlotsUseTheFirstSeedAndRootIsAcceptedAfterTheSubcommand) {
  const int rc = run_tool(
      "eval " + root_arg() + " --duration 2 --seeds 1 --first-seed 7 --controller pid --out '" + dir_.string() + "'",
      dir_ / "out.txt", dir_ / "err.txt");
  ASSERT_EQ(rc, 0) << slurp(dir_ / "err.txt");
  EXPECT_TRUE(fs::exists(dir_ / "pid" / "seed_7.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "pid" / "seed_0.csv"));
  const std::string gp = slurp(dir_ / "plots.gp");
  EXPECT_NE(gp.find("'pid/seed_7.csv'"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("seed_0.csv"), std::string::npos) << gp;
  EXPECT_NE(gp.find("(seed 7)"), std::string::npos) << gp;
  EXPECT_EQ(slurp(dir_ / "err.txt").find("gnuplot failed"), std::string::npos) << slurp(dir_ / "err.txt");
}

TEST(Report, JsonEscapesNamesAndWritesNullForNoRuns) {
  ControllerRuns c{"a \"quoted\" \\ name", {}};
  Metrics diverged;
  diverged.diverged = true;
  c.runs.push_back(diverged);
  const std::string text = results_json({"s\"1", 1.0, 1, 3}, {summarise(c)});
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["scenario"], "s\"1");
  EXPECT_EQ(j["first_seed"], 3);
  EXPECT_EQ(j["controllers"][0]["name"], c.name);
  EXPECT_EQ(j["controllers"][0]["diverged"], 1);
  EXPECT_TRUE(j["controllers"][0]["rms"]["x_m"]["mean"].is_null());
  EXPECT_EQ(j["controllers"][0]["rms"]["x_m"]["n"], 0);
}

TEST(Report, StatIsMeanAndSampleStd) {
  const Stat s = stat({1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.std, 1.0);
  EXPECT_EQ(s.n, 3);
  EXPECT_EQ(stat({4.0}).std, 0.0);
  EXPECT_TRUE(std::isnan(stat({}).mean));
}

TEST(Metrics, DivergenceRules) {
  State8 x;
  x.q << 0, 0, 1, 0, 0, 0, 0, 0;
  x.qd.setZero();
  EXPECT_EQ(divergence_reason(x), "");
  State8 y = x;
  y.q(idx::kTheta) = 1.6;
  EXPECT_EQ(divergence_reason(y), "tilt > 90 deg");
  y = x;
  y.q(idx::kAlphaY) = -1.6;
  EXPECT_EQ(divergence_reason(y), "swing > 90 deg");
  y = x;
  y.q(idx::kZ) = -0.01;
  EXPECT_EQ(divergence_reason(y), "ground (z < 0)");
  y = x;
  y.qd(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(divergence_reason(y), "non-finite state");
}

TEST(Metrics, AccumulatorRmsSettlingAndResidual) {
  // One push from 1 s to 1.5 s; 10 ms steps for 5 s; the swing is 0 before the push
  // (the reference), 5 deg from 1 s until 2 s, then 0 again.
  sim::Scenario s;
  s.events.resize(1);
  s.events[0].kind = sim::EventKind::kPush;
  s.events[0].t = 1.0;
  s.events[0].duration = 0.5;
  const Vector4d hover(100, 100, 100, 100);
  MetricsAccumulator acc(s, hover);
  for (int k = 1; k <= 500; ++k) {
    const double t = 0.01 * k;
    Errors e;
    e.e_p = Vector3d(0.1, 0.0, 0.0);
    e.swing = Vector2d(t >= 1.0 && t < 2.0 ? 5.0 * math::kDegToRad : 0.0, 0.0);
    acc.add(t, e, Vector4d(102, 98, 100, 100));
  }
  const Metrics m = acc.finish(5.0, 0, 0);
  EXPECT_NEAR(m.rms_pos[0], 0.1, 1e-12);
  EXPECT_NEAR(m.effort, std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(m.settled);
  EXPECT_NEAR(m.settling_time, 1.99 - 1.5, 1e-9);  // last step above 2 deg: t = 1.99
  EXPECT_NEAR(m.peak_swing_deg, 5.0, 1e-9);
  EXPECT_NEAR(m.residual_swing_deg, 5.0 * std::sqrt(50.0 / 351.0), 0.05);  // 50 of 351 steps at 5 deg
  EXPECT_FALSE(m.diverged);
}

TEST_F(TempDir, BadControllerConfigStopsWithOneLine) {
  fs::create_directories(dir_ / "cfg");
  std::ofstream(dir_ / "cfg" / "bad.yaml") << "type: anti_swing\nanti_swing: {E: 2.0}\n";
  const std::string cmd = std::string(ANTISWING_TOOL) + " --root '" + kRoot.string() +
                          "' eval --duration 1 --seeds 1 --controller bad --no-plots --config-dir '" +
                          (dir_ / "cfg").string() + "' --out '" + (dir_ / "o").string() + "' 2> '" +
                          (dir_ / "err.txt").string() + "' > /dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = slurp(dir_ / "err.txt");
  EXPECT_NE(err.find("key 'anti_swing.E'"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST_F(TempDir, BadScenarioFileExitsTwoWithTheStandardLine) {
  std::ofstream(dir_ / "bad.yaml") << "duration: -3\n";
  const int rc = run_tool(root_arg() + " eval --seeds 1 --controller pid --no-plots --scenario '" +
                              (dir_ / "bad.yaml").string() + "' --out '" + (dir_ / "o").string() + "'",
                          dir_ / "out.txt", dir_ / "err.txt");
  EXPECT_EQ(rc, 2);
  const std::string err = slurp(dir_ / "err.txt");
  EXPECT_EQ(err.rfind("antiswing: " + (dir_ / "bad.yaml").string() + ": key 'duration': value '-3': expected", 0), 0u)
      << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST_F(TempDir, BadCommandLineExitsTwoWithOneLine) {
  for (const std::string args : {"eval --controller pid --seeds 0", "frobnicate", "eval",
                                 "tune --controller anti_swing_thesis", "eval --controller pid --format xml"}) {
    EXPECT_EQ(run_tool(args, dir_ / "out.txt", dir_ / "err.txt"), 2) << args;
    const std::string err = slurp(dir_ / "err.txt");
    EXPECT_EQ(err.rfind("antiswing: ", 0), 0u) << args << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
  }
}

TEST_F(TempDir, TuneOnAnEvaluationScenarioExitsTwo) {
  const int rc = run_tool(root_arg() +
                              " tune --controller pid --scenario config/scenarios/hover_push_wind.yaml --budget 1"
                              " --out '" +
                              (dir_ / "pid.yaml").string() + "'",
                          dir_ / "out.txt", dir_ / "err.txt");
  EXPECT_EQ(rc, 2);
  const std::string err = slurp(dir_ / "err.txt");
  EXPECT_NE(err.find("hover_push_wind.yaml: key 'evaluation': value 'true': expected false"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "pid.yaml"));
}

TEST(Tune, SeedsAndCostFormulaHaveOneDefinition) {
  EXPECT_EQ(TuneOptions{}.seeds, tuning_seeds());
  EXPECT_EQ(tuning_seeds(2), (std::vector<std::uint64_t>{kFirstTuningSeed, kFirstTuningSeed + 1}));
  EXPECT_EQ(tuning_cost_formula(),
            "cost = ||RMS pos||/0.05 m + ||RMS att||/5 deg + ||RMS swing||/5 deg + residual swing/2 deg"
            " (+100..200 if diverged)");
}

}  // namespace
}  // namespace antiswing::tools

namespace antiswing::tools {
namespace {

TEST_F(TempDir, EvalMcapIsTheFlightsBusTrafficAsTheRecorderWritesIt) {
  const int rc = run_tool(
      "eval " + root_arg() + " --duration 2 --seeds 1 --controller pid --no-plots --mcap --out '" + dir_.string() + "'",
      dir_ / "out.txt", dir_ / "err.txt");
  ASSERT_EQ(rc, 0) << slurp(dir_ / "err.txt");
  const fs::path file = dir_ / "mcap" / "pid" / "seed_0.mcap";
  ASSERT_TRUE(fs::exists(file));
  std::ifstream in(file, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const recording::McapContents c = recording::read_mcap(bytes);
  EXPECT_TRUE(c.has_summary);
  EXPECT_FALSE(c.truncated);
  std::map<std::string, std::uint16_t> by_topic;
  for (const auto& [id, ch] : c.channels) {
    by_topic[ch.topic] = id;
    EXPECT_EQ(ch.message_encoding, "cdr") << ch.topic;
    EXPECT_EQ(c.schemas.at(ch.schema_id).encoding, "omgidl") << ch.topic;
  }
  for (const char* t : {"vehicle/state", "control/wrench", "actuators/motors", "safety/status", "mocap/pose",
                        "payload/swing", "sensors/imu", "setpoint", "command/arming"})
    EXPECT_TRUE(by_topic.contains(t)) << t;
  // publish_time = timestamp_sample; log times increase with the simulated time.
  const auto trace = recording::extract_flight_trace(c);
  EXPECT_TRUE(trace.had_setpoint);
  EXPECT_EQ(trace.undecodable, 0u);
  EXPECT_GT(trace.rows.size(), 500u);  // 250 Hz vehicle/state over power-up + 2 s
  ASSERT_FALSE(trace.safety.empty());
  EXPECT_EQ(trace.safety.back().state, 0) << trace.safety.back().reason;  // NOMINAL at the end
  std::uint64_t last = 0;
  for (const auto& m : c.messages) {
    ASSERT_GE(m.log_time, last);
    last = m.log_time;
  }
}

}  // namespace
}  // namespace antiswing::tools
