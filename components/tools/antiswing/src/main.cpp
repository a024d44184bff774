/// `antiswing`: the project's command-line tool.
///   antiswing [--root DIR] eval --scenario S --controller NAME [--controller NAME ...] --seeds N --out DIR
///   antiswing [--root DIR] eval --envelope E --controller NAME [...] [--cases N] --out DIR
///             [--graph deploy/graphs/sim.yaml] [--mcap] [--traces] [--jobs J]
///   antiswing [--root DIR] tune --controller NAME --scenario S --budget N --seeds K --out FILE
///   antiswing [--root DIR] tune --controller NAME --envelope E --search cmaes --cases N --budget B --out FILE
///             [--jobs J]
///   antiswing [--root DIR] margins --controller NAME [--envelope E] [--hops H] [--cable-points N]
///   antiswing [--root DIR] schedule-search --controller NAME [--kp-min N] [--cable L ...] [--jobs J]
///   antiswing config-docs
///   antiswing record|info|plot|repair|view ...   (runs antiswing-record, docs/recording.md)
///   antiswing launch GRAPH ... | restart NAME --run-dir DIR   (runs antiswing-launch, docs/graph.md)
///   antiswing topic list|echo|hz|delay ... | safety | push|wind|clasp|unclasp | arm|disarm|kill|reset
///             (runs antiswing-topic, docs/tools.md)
/// Paths are relative to --root (default: the current directory, the repository root);
/// --root and --log-level are accepted before or after the subcommand. Exit codes as every
/// antiswing process (docs/runtime.md): 2 with one line on a bad command line or config file.
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "antiswing/config/doc_writer.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/config/yaml_writer.hpp"
#include "antiswing/control/factory.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/simulator/scenario.hpp"
#include "antiswing/simulator/vehicle_params.hpp"
#include "antiswing/tools/cost.hpp"
#include "antiswing/tools/envelope.hpp"
#include "antiswing/tools/eval.hpp"
#include "antiswing/tools/margins.hpp"
#include "antiswing/tools/parallel.hpp"
#include "antiswing/tools/report.hpp"
#include "antiswing/tools/tune.hpp"

namespace fs = std::filesystem;
using namespace antiswing;

namespace {

/// Creates the parent directories of an output file and checks that they can be written, before
/// a long run (a tuning job must not end in an unwritable --out). Throws ConfigError (exit 2).
void prepare_output(const fs::path& file, const std::string& key) {
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || ::access(dir.c_str(), W_OK) != 0)
    throw config::ConfigError(
        fmt::format("{}: value '{}': expected a file in a directory that can be created and "
                    "written ({})",
                    key, file.string(), ec ? ec.message() : std::strerror(errno)));
}

/// Throws if the stream to `file` failed (opening, writing or flushing).
void check_written(std::ofstream& os, const fs::path& file) {
  os.flush();
  if (!os) throw std::runtime_error(fmt::format("cannot write {}: {}", file.string(), std::strerror(errno)));
}

int eval_command(const tools::EvalOptions& opt, const fs::path& out, const std::string& format, bool plots) {
  const tools::EvalInputs in = tools::load_eval_inputs(opt);
  if (!in.scenario.evaluation) spdlog::warn("'{}' is a tuning scenario (evaluation: false)", in.scenario.name);
  fs::create_directories(out);
  for (const auto& [name, cfg] : in.controllers) fs::create_directories(out / name);
  std::ofstream summary(out / "summary.csv");
  tools::write_summary_header(summary);
  const auto runs =
      tools::run_eval(in, opt, [&](const std::string& name, std::uint64_t seed, const tools::RunResult& r) {
        std::ofstream csv(out / name / fmt::format("seed_{}.csv", seed));
        tools::write_trace_csv(csv, r);
        tools::write_summary_row(summary, name, seed, r.metrics);
      });
  std::vector<tools::ControllerSummary> summaries;
  summaries.reserve(runs.size());
  for (const auto& c : runs) summaries.push_back(tools::summarise(c));
  const tools::EvalInfo info = tools::eval_info(in, opt);
  const std::string table = tools::markdown_table(info, summaries);
  const std::string json = tools::results_json(info, summaries);
  std::ofstream(out / "table.md") << table;
  std::ofstream(out / "results.json") << json;
  std::cout << (format == "json" ? json : table);
  if (plots) {
    {
      std::ofstream gp(out / "plots.gp");
      tools::write_plot_script(gp, opt.controllers, in.scenario.name, opt.first_seed);
    }
    tools::render_plots(out);
  }
  return runtime::kExitOk;
}

/// Loads an envelope file and draws its first `cases` cases (0: all).
std::pair<tools::EnvelopeConfig, std::vector<tools::EnvelopeCase>> load_envelope(const fs::path& root,
                                                                                 const std::string& file, int cases) {
  const auto env = config::load_file<tools::EnvelopeConfig>(root / file);
  const auto nominal = config::load_file<sim::VehicleParams>(root / env.vehicle);
  std::vector<tools::EnvelopeCase> cs;
  const int n = cases > 0 ? std::min(cases, env.cases) : env.cases;
  cs.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) cs.push_back(tools::draw_case(env, nominal, k));
  return {env, cs};
}

int envelope_command(const fs::path& root, const std::string& file, const tools::EvalOptions& opt, int cases,
                     const fs::path& out, bool traces, int jobs) {
  const auto loaded = load_envelope(root, file, cases);
  const auto& env = loaded.first;  // named references, not a structured binding: the case lambda captures them
  const auto& cs = loaded.second;
  if (!env.evaluation) spdlog::warn("'{}' is a tuning envelope (evaluation: false)", env.name);
  std::vector<std::pair<std::string, std::vector<tools::CaseMetrics>>> results;
  for (const auto& name : opt.controllers) {
    const auto cfg = config::load_file<control::ControllerConfig>(root / opt.config_dir / (name + ".yaml"));
    std::vector<tools::CaseMetrics> ms(cs.size());
    if (traces) fs::create_directories(root / out / name);
    if (!opt.mcap_dir.empty()) fs::create_directories(root / opt.mcap_dir / name);
    // Case i's metrics go to ms[i], its files are its own: the same output for any --jobs.
    tools::parallel_for(static_cast<int>(cs.size()), jobs, [&](int i) {
      const auto& c = cs[static_cast<std::size_t>(i)];
      tools::RunOptions run = opt.run;
      const std::string stem = fmt::format("case_{}", c.seed);
      if (!opt.mcap_dir.empty()) run.mcap = root / opt.mcap_dir / name / (stem + ".mcap");
      tools::RunResult traced;
      ms[static_cast<std::size_t>(i)] = tools::run_case(c, name, cfg, run, traces ? &traced.trace : nullptr);
      if (traces) {
        const fs::path f = root / out / name / (stem + ".csv");
        std::ofstream csv(f);
        tools::write_trace_csv(csv, traced);
        check_written(csv, f);
      }
    });
    int div = 0;
    for (const auto& m : ms) div += m.diverged ? 1 : 0;
    spdlog::info("{}: {} cases, {} diverged", name, ms.size(), div);
    results.emplace_back(name, std::move(ms));
  }
  const std::string table = tools::envelope_report(env, cs, results);
  fs::create_directories(root / out);
  std::ofstream(root / out / "envelope.md") << table;
  std::ofstream(root / out / "envelope.csv") << tools::envelope_csv(cs, results);
  {
    std::ofstream os(root / out / "cases.txt");
    for (const auto& c : cs) os << c.seed << ": " << c.summary << "\n";
  }
  std::cout << table;
  return runtime::kExitOk;
}

struct TuneArgs {
  std::string name, scenario = "config/scenarios/tune_push.yaml", from, out;
  int budget = 200, seeds = tools::kDefaultTuningSeeds;
  std::uint64_t rng_seed = 1;
  double sigma0 = 0.07;  ///< CMA-ES initial step, normalised box units (--search cmaes)
  double rate = 0.0;
  std::vector<double> also_rates;
  std::string envelope, search = "es";
  int cases = 12;
  int jobs = 1;
  std::string graph = "deploy/graphs/sim.yaml";
};

/// Tuning over a fixed sample of the tuning envelope with CMA-ES (same budget for every setting).
int tune_envelope_command(const fs::path& root, const TuneArgs& a) {
  const auto loaded = load_envelope(root, a.envelope, a.cases);
  const auto& env = loaded.first;  // named references, not a structured binding: lambdas capture them
  const auto& cs = loaded.second;
  if (env.evaluation)
    throw config::ConfigError(
        fmt::format("{}: key 'evaluation': value 'true': expected false (tune on a tuning "
                    "envelope, never on an evaluation envelope)",
                    (root / a.envelope).string()));
  const control::ControllerConfig init = config::load_file<control::ControllerConfig>(root / a.from);
  prepare_output(root / a.out, "--out");
  tools::RunOptions run;
  run.root = root;
  run.graph = a.graph;
  auto cost = [&cs, &a, &run](const control::ControllerConfig& cfg) {
    std::vector<double> costs(cs.size());
    tools::parallel_for(static_cast<int>(cs.size()), a.jobs, [&](int i) {
      const auto& c = cs[static_cast<std::size_t>(i)];
      costs[static_cast<std::size_t>(i)] = tools::case_cost(tools::run_case(c, a.name, cfg, run), c);
    });
    double s = 0.0;
    for (double c : costs) s += c;  // in case order: the same sum for any --jobs
    return s / static_cast<double>(cs.size());
  };
  tools::CmaesOptions co;
  co.budget = a.budget;
  co.rng_seed = a.rng_seed;
  co.sigma0 = a.sigma0;
  int restarts = 0;
  const auto res = tools::tune_cmaes(
      a.name, init, cost, co,
      [](int e, double c, double sigma) { spdlog::info("eval {:4d}  best cost {:.4f}  sigma {:.3f}", e, c, sigma); },
      &restarts);
  control::ControllerConfig best = res.best;
  config::validate(best, "tuned " + a.name);
  auto write = [&](const fs::path& file, control::ControllerConfig c, const std::string& extra) {
    std::ofstream os(root / file);
    os << "# " << a.name << extra << ": gains from the envelope search (CMA-ES with IPOP restarts, "
       << "components/tools/antiswing/src/cmaes.cpp, tune.cpp).\n"
       << fmt::format(
              "# command: antiswing tune --controller {} --envelope {} --search cmaes --cases {} --from {} "
              "--budget {} --rng-seed {} --sigma0 {} --out {}\n",
              a.name, a.envelope, a.cases, a.from, a.budget, a.rng_seed, a.sigma0, a.out)
       << fmt::format(
              "# tuning envelope '{}' (evaluation: false), cases with seeds {}..{} (disjoint from the "
              "evaluation envelope); controllers at the drawn rates; budget {} evaluations, {} generations, "
              "{} restarts; mean case cost initial {:.4f} -> best {:.4f}\n",
              env.name, cs.front().seed, cs.back().seed, res.evaluations, res.accepted, restarts, res.initial_cost,
              res.best_cost)
       << "# case cost (envelope.cpp case_cost): " << tools::case_cost_formula() << "\n";
    config::write_yaml(os, c);
    check_written(os, root / file);
  };
  write(a.out, best, "");
  if (a.name == "anti_swing") {
    control::ControllerConfig ng = best;
    ng.anti_swing.use_gamma = false;
    write(fs::path(a.out).parent_path() / "anti_swing_no_gamma.yaml", ng,
          " with use_gamma: false (anti_swing_no_gamma: the anti_swing gains with gamma held at 0)");
    control::ControllerConfig lin = best;
    lin.anti_swing.robust_adaptive = false;
    write(fs::path(a.out).parent_path() / "anti_swing_linear.yaml", lin,
          " with robust_adaptive: false (anti_swing_linear: Delta_tau = 0, no adaptation, same gains)");
  }
  std::cout << fmt::format("{}: cost {:.4f} -> {:.4f} in {} evaluations; wrote {}\n", a.name, res.initial_cost,
                           res.best_cost, res.evaluations, a.out);
  return runtime::kExitOk;
}

int tune_command(const fs::path& root, const TuneArgs& a) {
  prepare_output(root / a.out, "--out");
  const fs::path scenario_path = root / a.scenario;
  const sim::Scenario scenario = config::load_file<sim::Scenario>(scenario_path);
  scenario.check();
  if (scenario.evaluation)
    throw config::ConfigError(
        fmt::format("{}: key 'evaluation': value 'true': expected false (tune on a tuning "
                    "scenario, never on an evaluation scenario)",
                    scenario_path.string()));
  const sim::VehicleParams vehicle = tools::load_vehicle(root, scenario);
  const control::ControllerConfig init = config::load_file<control::ControllerConfig>(root / a.from);
  tools::TuneOptions opt;
  opt.budget = a.budget;
  opt.seeds = tools::tuning_seeds(a.seeds);
  opt.rng_seed = a.rng_seed;
  opt.run.controller_rate_hz = a.rate;
  opt.run.root = root;
  opt.run.graph = a.graph;
  opt.also_rates_hz = a.also_rates;
  const double main_rate = a.rate > 0.0 ? a.rate : init.rate_hz;
  std::string rate_flags = a.rate > 0.0 ? fmt::format(" --rate {:g}", a.rate) : std::string();
  std::string rates_text = fmt::format("{:g} Hz", main_rate);
  for (double r : a.also_rates) {
    rate_flags += fmt::format(" --also-rate {:g}", r);
    rates_text += fmt::format(" and {:g} Hz", r);
  }
  const auto res = tools::tune(vehicle, scenario, a.name, init, opt, [](int e, double c, double sigma) {
    if (e % 10 == 0 || e == 1) spdlog::info("eval {:4d}  best cost {:.4f}  sigma {:.3f}", e, c, sigma);
  });
  control::ControllerConfig best = res.best;
  best.rate_hz = main_rate;  // the file states the rate its gains were tuned at
  config::validate(best, "tuned " + a.name);
  auto write = [&](const fs::path& file, control::ControllerConfig c, const std::string& extra) {
    std::ofstream os(root / file);
    os << "# " << a.name << extra << ": gains from the automated search (components/tools/antiswing/src/tune.cpp).\n"
       << fmt::format(
              "# command: antiswing tune --controller {} --scenario {} --from {} --budget {} --seeds {} "
              "--rng-seed {}{} --out {}\n",
              a.name, a.scenario, a.from, a.budget, a.seeds, a.rng_seed, rate_flags, a.out)
       << fmt::format(
              "# tuning seeds {}..{} (never evaluation seeds) at controller rate {}; budget {} evaluations; "
              "cost (mean over seeds and rates) initial {:.4f} -> best {:.4f}; {} accepted steps\n",
              opt.seeds.front(), opt.seeds.back(), rates_text, res.evaluations, res.initial_cost, res.best_cost,
              res.accepted)
       << "# " << tools::tuning_cost_formula() << "\n";
    config::write_yaml(os, c);
    check_written(os, root / file);
  };
  write(a.out, best, "");
  if (a.name == "anti_swing") {
    // The ablation names the tuned file as its base and overrides one key (docs/config.md).
    const fs::path out(a.out);
    std::ofstream os(root / out.parent_path() / "anti_swing_no_gamma.yaml");
    os << "# anti_swing_no_gamma: the anti_swing gains with gamma held at 0 (the thesis' gamma ablation),\n"
       << "# written by antiswing tune --controller anti_swing: every key from the base, only use_gamma differs.\n"
       << "base: " << out.filename().string() << "\nanti_swing:\n  use_gamma: false\n";
    check_written(os, root / out.parent_path() / "anti_swing_no_gamma.yaml");
  }
  std::cout << fmt::format("{}: cost {:.4f} -> {:.4f} in {} evaluations; wrote {}\n", a.name, res.initial_cost,
                           res.best_cost, res.evaluations, a.out);
  return runtime::kExitOk;
}

struct MarginArgs {
  std::string controller;
  std::string config_dir = "config/controller";
  std::string envelope = "config/envelope/eval.yaml";
  tools::MarginOptions opt;
};

/// `antiswing margins`: the linear part of an anti_swing setting over the envelope's corners
/// (docs/eval.md, "Linear margins").
int margins_command(const fs::path& root, const MarginArgs& a) {
  const fs::path file = root / a.config_dir / (a.controller + ".yaml");
  const auto cfg = config::load_file<control::ControllerConfig>(file);
  if (cfg.type != control::ControllerType::kAntiSwing)
    throw config::ConfigError(fmt::format("{}: type: {}: margins linearises anti_swing settings only", file.string(),
                                          control::to_string(cfg.type)));
  tools::LinearisedAntiSwing law;
  const bool scheduled = !cfg.anti_swing.swing_schedule.cable.empty();
  try {
    law = tools::linearise(cfg.anti_swing);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(fmt::format("{}: anti_swing.attitude_loop: {}", file.string(), e.what()));
  }
  const auto env = config::load_file<tools::EnvelopeConfig>(root / a.envelope);
  const auto nominal = config::load_file<sim::VehicleParams>(root / env.vehicle);
  const std::vector<double> cables = tools::margin_cables(env, a.opt);
  std::vector<tools::LinearisedAntiSwing> per_cable;  // a swing schedule: linearised at each cable
  per_cable.reserve(cables.size());
  for (const double L : cables) per_cable.push_back(scheduled ? tools::linearise(cfg.anti_swing, L) : law);
  const auto rows = tools::envelope_margins(per_cable, env, nominal, a.opt);
  std::cout << fmt::format(
      "Linear part of '{}' (robust term and adaptation off) over the corners of envelope '{}', {} control "
      "period(s) of hops added to the command path\n\n",
      a.controller, env.name, a.opt.hops);
  std::cout << "| axis | kp (N/m) | kd (N s/m) | k_swing (N/rad) | k_swing_rate (N s/rad) | tilt (rad/N) | "
               "torque kp (N m/rad) | torque kd (N m s/rad) |\n|---|---|---|---|---|---|---|---|\n";
  // A swing schedule: the lateral rows at each cable (the estimate held there).
  for (std::size_t i = 0; i < (scheduled ? cables.size() : 1); ++i) {
    const std::string where = scheduled ? fmt::format(" at L {:.2f} m", cables[i]) : "";
    for (const auto& [name, l] : {std::pair{"x", per_cable[i].x}, std::pair{"y", per_cable[i].y}})
      std::cout << fmt::format("| {}{} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} |\n", name, where,
                               l.kp, l.kd, l.k_swing, l.k_swing_rate, l.tilt_per_newton, l.torque_kp, l.torque_kd);
  }
  std::cout << fmt::format(
      "\nvertical: kp {:.4g} N/m, kd {:.4g} N s/m; yaw: kp {:.4g} N m/rad, kd {:.4g} N m s/rad\n\n", law.z.kp, law.z.kd,
      law.yaw.kp, law.yaw.kd);
  std::cout << tools::margins_table(rows, env.ranges.rates_hz, cables);
  return runtime::kExitOk;
}

struct ScheduleSearchArgs {
  std::string controller;
  std::string config_dir = "config/controller";
  std::string tuning = "config/envelope/tune.yaml";
  std::string nominal = "config/envelope/margins_nominal.yaml";
  std::string corners = "config/envelope/eval.yaml";
  std::vector<double> cables;  ///< empty: the setting's schedule's
  int jobs = 1;
  tools::RowSearchOptions opt;
};

/// `antiswing schedule-search`: the lateral row of each cable of an anti_swing setting's swing
/// schedule for the swing's linear settling after a push (docs/eval.md, "Schedule search").
int schedule_search_command(const fs::path& root, ScheduleSearchArgs a) {
  const fs::path file = root / a.config_dir / (a.controller + ".yaml");
  const auto cfg = config::load_file<control::ControllerConfig>(file);
  if (cfg.type != control::ControllerType::kAntiSwing ||
      cfg.anti_swing.attitude_loop != control::AttitudeLoop::kInnerPd)
    throw config::ConfigError(
        fmt::format("{}: type: {}: schedule-search needs an anti_swing setting with attitude_loop: inner_pd",
                    file.string(), control::to_string(cfg.type)));
  if (a.cables.empty()) a.cables = cfg.anti_swing.swing_schedule.cable;
  if (a.cables.empty())
    throw config::ConfigError(fmt::format(
        "{}: anti_swing.swing_schedule.cable: []: schedule-search needs cables (or --cable)", file.string()));
  const auto tuning = config::load_file<tools::EnvelopeConfig>(root / a.tuning);
  const auto nominal = config::load_file<tools::EnvelopeConfig>(root / a.nominal);
  const auto corners = config::load_file<tools::EnvelopeConfig>(root / a.corners);
  const auto vehicle = config::load_file<sim::VehicleParams>(root / tuning.vehicle);
  std::vector<tools::RowSearchResult> res(a.cables.size());
  tools::parallel_for(static_cast<int>(a.cables.size()), a.jobs, [&](int i) {
    tools::RowSearchOptions o = a.opt;
    o.cable = a.cables[static_cast<std::size_t>(i)];
    res[static_cast<std::size_t>(i)] = tools::search_lateral_row(cfg.anti_swing, tuning, nominal, corners, vehicle, o);
  });
  std::cout << fmt::format(
      "Lateral rows of '{}' for the linear swing settling after a push peaking at {:g} deg: mean over {} plants of "
      "'{}' (seed {}) + 0.5 x worst nominal plant of '{}', every corner of '{}' at its lowest rate decaying faster "
      "than {:g}/s, kp >= {:g} N/m; CMA-ES, {} evaluations per cable\n\n",
      a.controller, a.opt.peak_deg, a.opt.plants, tuning.name, a.opt.rng_seed, nominal.name, corners.name,
      a.opt.corner_decay, a.opt.kp_min, a.opt.budget);
  std::cout << "| cable (m) | lambda | gamma_a | gamma_u | upsilon_u | mean settling (s) | worst nominal (s) | "
               "worst corner (1/s) |\n|---|---|---|---|---|---|---|---|\n";
  std::string cols[4];
  for (std::size_t i = 0; i < res.size(); ++i) {
    const auto& r = res[i];
    std::cout << fmt::format("| {:.2f} start | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.2f} | {:.2f} | {:.3f} |\n",
                             a.cables[i], r.start.lambda, r.start.gamma_a, r.start.gamma_u, r.start.upsilon_u,
                             r.start_mean_settling, r.start_nominal_settling, r.start_corner_growth);
    std::cout << fmt::format("| {:.2f} found | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.2f} | {:.2f} | {:.3f} |\n",
                             a.cables[i], r.best.lambda, r.best.gamma_a, r.best.gamma_u, r.best.upsilon_u,
                             r.mean_settling, r.nominal_settling, r.corner_growth);
    const char* sep = i == 0 ? "" : ", ";
    cols[0] += fmt::format("{}{:.4g}", sep, r.best.upsilon_u);
    cols[1] += fmt::format("{}{:.4g}", sep, r.best.gamma_u);
    cols[2] += fmt::format("{}{:.4g}", sep, r.best.lambda);
    cols[3] += fmt::format("{}{:.4g}", sep, r.best.gamma_a);
  }
  std::string cable_col;
  for (std::size_t i = 0; i < a.cables.size(); ++i) cable_col += fmt::format("{}{:g}", i == 0 ? "" : ", ", a.cables[i]);
  std::cout << fmt::format(
      "\nswing_schedule:\n  cable: [{}]\n  upsilon_u: [{}]\n  gamma_u: [{}]\n  lambda: [{}]\n  gamma_a: [{}]\n",
      cable_col, cols[0], cols[1], cols[2], cols[3]);
  return runtime::kExitOk;
}

int config_docs_command() {
  auto section = [](const char* title, const char* file, auto tag) {
    using T = decltype(tag);
    std::cout << "## " << title << "\n\n" << file << "\n\n";
    config::write_markdown<T>(std::cout);
    std::cout << "\n";
  };
  section("Controller (ControllerConfig)", "config/controller/<name>.yaml", control::ControllerConfig{});
  section("Vehicle (vehicle::VehicleParams, components/common/vehicle)", "config/vehicle/*.yaml", sim::VehicleParams{});
  section("Scenario (sim::Scenario, simulator helper)", "config/scenarios/*.yaml", sim::Scenario{});
  section("Envelope (tools::EnvelopeConfig, `antiswing eval|tune --envelope`, docs/eval.md)", "config/envelope/*.yaml",
          tools::EnvelopeConfig{});
  return runtime::kExitOk;
}

}  // namespace

namespace {

/// `antiswing SUB ...` for the subcommands that live in their own executables beside this one
/// (built with DDS): record, info, plot, repair, view -> antiswing-record (docs/recording.md);
/// launch, restart, swap -> antiswing-launch (docs/graph.md); topic, safety, push, wind, clasp,
/// unclasp, arm, disarm, kill, reset -> antiswing-topic (docs/tools.md). Replaces this process; returns an exit
/// code only if that is impossible.
std::optional<int> dispatch_to_sibling(int argc, char** argv) {
  if (argc < 2) return std::nullopt;
  const std::string_view sub = argv[1];
  std::string exe_name;
  bool keep_sub = true;
  if (sub == "record" || sub == "info" || sub == "plot" || sub == "repair" || sub == "view") {
    exe_name = "antiswing-record";
  } else if (sub == "launch") {
    exe_name = "antiswing-launch";
    keep_sub = false;  // antiswing launch GRAPH ... = antiswing-launch GRAPH ...
  } else if (sub == "restart" || sub == "swap") {
    exe_name = "antiswing-launch";
  } else if (sub == "topic") {
    exe_name = "antiswing-topic";
    keep_sub = false;  // antiswing topic list = antiswing-topic list
  } else if (sub == "safety" || sub == "push" || sub == "wind" || sub == "clasp" || sub == "unclasp" || sub == "arm" ||
             sub == "disarm" || sub == "kill" || sub == "reset") {
    exe_name = "antiswing-topic";
  } else {
    return std::nullopt;
  }
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string exe = ((ec ? std::filesystem::path(".") : self.parent_path()) / exe_name).string();
  std::vector<char*> args{const_cast<char*>(exe.c_str())};
  for (int i = keep_sub ? 1 : 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  ::execv(exe.c_str(), args.data());
  std::fprintf(stderr, "antiswing: '%s' needs %s, which is not beside this binary (%s); a build without DDS has none\n",
               argv[1], exe_name.c_str(), exe.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto rc = dispatch_to_sibling(argc, argv)) return *rc;
  CLI::App app{"antiswing: evaluation, tuning and documentation tool"};
  app.require_subcommand(1);
  app.fallthrough();  // --root and --log-level also after the subcommand
  std::string root = ".", log_level = "info";
  app.add_option("--root", root, "repository root that relative paths refer to (before or after the subcommand)");
  app.add_option("--log-level", log_level, "log level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));

  auto* eval = app.add_subcommand("eval", "closed-loop runs of one scenario for several controllers and seeds");
  tools::EvalOptions eopt;
  std::string scenario = eopt.scenario.string(), config_dir = eopt.config_dir.string(), out = "runs/eval",
              format = "table";
  bool no_plots = false;
  eval->add_option("--scenario", scenario, "scenario YAML");
  eval->add_option("--controller", eopt.controllers, "controller setting (config/controller/<name>.yaml)")->required();
  std::string envelope;
  int env_cases = 0;
  auto* envelope_opt =
      eval->add_option("--envelope", envelope, "envelope YAML: Monte Carlo over the envelope instead of one scenario");
  eval->add_option("--cases", env_cases, "with --envelope: only the first N cases (0: all)")
      ->check(CLI::Range(0, 1000000));
  eval->add_option("--config-dir", config_dir, "directory of the controller YAML files");
  eval->add_option("--seeds", eopt.seeds, "number of seeds")->check(CLI::Range(1, 10000));
  eval->add_option("--first-seed", eopt.first_seed, "first seed");
  eval->add_option("--out", out, "output directory");
  eval->add_option("--format", format, "table or json")->check(CLI::IsMember({"table", "json"}));
  eval->add_option("--rate", eopt.run.controller_rate_hz,
                   "controller rate, Hz (default: the controller config's rate_hz)");
  eval->add_option("--duration", eopt.run.duration, "override the scenario duration, s");
  eval->add_flag("--no-plots", no_plots, "do not call gnuplot");
  eval->add_option("--graph", eopt.run.graph, "graph file flown (composed in one process, docs/eval.md)");
  bool mcap = false;
  eval->add_flag("--mcap", mcap,
                 "also write every flight's bus traffic as MCAP: <out>/mcap/<controller>/seed_<k>.mcap "
                 "(with --envelope: case_<seed>.mcap)");
  bool traces = false;
  eval->add_flag("--traces", traces,
                 "with --envelope: also write every case's trace (100 Hz, the columns of seed_<k>.csv) as "
                 "<out>/<controller>/case_<seed>.csv")
      ->needs(envelope_opt);
  int jobs = 1;
  eval->add_option("--jobs", jobs,
                   "with --envelope: fly this many cases at once, one thread each (the same figures for any "
                   "number; default 1)")
      ->check(CLI::Range(1, 256))
      ->needs(envelope_opt);

  auto* tune = app.add_subcommand("tune", "automated gain search on a tuning scenario");
  TuneArgs targs;
  const CLI::Validator tunable(
      [](std::string& name) {
        return name == "anti_swing_thesis"
                   ? std::string("anti_swing_thesis keeps the thesis gains verbatim and is never tuned")
                   : std::string();
      },
      "NAME");
  tune->add_option("--controller", targs.name, "controller setting to tune")->required()->check(tunable);
  tune->add_option("--scenario", targs.scenario, "tuning scenario YAML");
  tune->add_option("--from", targs.from, "start point (default config/controller/tune_init/<name>.yaml)");
  tune->add_option("--budget", targs.budget, "cost evaluations")->check(CLI::Range(1, 100000));
  tune->add_option("--seeds", targs.seeds, fmt::format("tuning seeds per evaluation ({}...)", tools::kFirstTuningSeed))
      ->check(CLI::Range(1, 100));
  tune->add_option("--rng-seed", targs.rng_seed, "seed of the search");
  tune->add_option("--sigma0", targs.sigma0,
                   "with --search cmaes: initial step in normalised knob units (a log knob spans x900: 0.07 is a "
                   "factor ~1.6)")
      ->check(CLI::Range(1e-4, 1.0));
  tune->add_option("--rate", targs.rate, "controller rate, Hz (default: config); written as rate_hz");
  tune->add_option("--also-rate", targs.also_rates,
                   "also run every candidate at this controller rate, Hz (repeatable; cost = mean over all rates)")
      ->check(CLI::Range(1.0, 1000.0));
  tune->add_option("--out", targs.out, "output YAML (default config/controller/<name>.yaml)");
  tune->add_option("--envelope", targs.envelope, "tuning envelope YAML (with --search cmaes)");
  tune->add_option("--search", targs.search, "es ((1+1)-ES on --scenario) or cmaes (CMA-ES on --envelope)")
      ->check(CLI::IsMember({"es", "cmaes"}));
  tune->add_option("--cases", targs.cases, "with --envelope: the first N cases are the sample of every evaluation")
      ->check(CLI::Range(1, 100000));
  tune->add_option("--graph", targs.graph, "graph file flown (composed in one process)");
  tune->add_option("--jobs", targs.jobs,
                   "with --envelope: fly this many cases of an evaluation at once (the same search for any number)")
      ->check(CLI::Range(1, 256));

  auto* margins = app.add_subcommand(
      "margins", "linear stability of an anti_swing setting's linear part over an envelope's corners");
  MarginArgs margs;
  margins->add_option("--controller", margs.controller, "anti_swing setting (config/controller/<name>.yaml)")
      ->required();
  margins->add_option("--config-dir", margs.config_dir, "directory of the controller YAML files");
  margins->add_option("--envelope", margs.envelope, "envelope YAML whose ranges give the corners");
  margins
      ->add_option("--hops", margs.opt.hops,
                   "control periods added to the command path for the graph's hops (default 0)")
      ->check(CLI::Range(0, 100));
  margins->add_option("--cable-points", margs.opt.cable_points, "cable lengths over the range (default 4)")
      ->check(CLI::Range(1, 100));

  auto* ssearch = app.add_subcommand(
      "schedule-search", "lateral rows of an anti_swing swing schedule for the linear swing settling after a push");
  ScheduleSearchArgs sargs;
  ssearch->add_option("--controller", sargs.controller, "anti_swing setting (config/controller/<name>.yaml)")
      ->required();
  ssearch->add_option("--config-dir", sargs.config_dir, "directory of the controller YAML files");
  ssearch->add_option("--tuning", sargs.tuning, "envelope whose ranges the plants are drawn from");
  ssearch->add_option("--nominal", sargs.nominal, "envelope of the nominal plants (payload min/mid/max, every rate)");
  ssearch->add_option("--corners", sargs.corners, "envelope whose corners must decay (at its lowest rate)");
  ssearch->add_option("--cable", sargs.cables, "cable length(s) to search, m (default: the setting's schedule)");
  ssearch->add_option("--kp-min", sargs.opt.kp_min, "floor of the row's position stiffness kp, N/m")
      ->check(CLI::Range(0.0, 1e3));
  ssearch->add_option("--plants", sargs.opt.plants, "plants drawn from --tuning per cable")
      ->check(CLI::Range(1, 10000));
  ssearch->add_option("--peak-deg", sargs.opt.peak_deg, "the push's swing peak, deg")->check(CLI::Range(2.5, 90.0));
  ssearch->add_option("--corner-decay", sargs.opt.corner_decay, "every corner decays faster than this, 1/s")
      ->check(CLI::Range(0.0, 10.0));
  ssearch->add_option("--budget", sargs.opt.budget, "cost evaluations per cable")->check(CLI::Range(1, 1000000));
  ssearch->add_option("--rng-seed", sargs.opt.rng_seed, "seed of the plants' draws and of the search");
  ssearch->add_option("--jobs", sargs.jobs, "cables searched at once (the same result for any number)")
      ->check(CLI::Range(1, 256));

  auto* docs = app.add_subcommand("config-docs", "print the key tables of every config struct");
  return runtime::run_main("antiswing", app, argc, argv, [&] {
    if (eval->parsed()) {
      eopt.root = root;
      eopt.scenario = scenario;
      eopt.config_dir = config_dir;
      eopt.run.root = root;
      if (mcap) eopt.mcap_dir = fs::path(out) / "mcap";
      if (!envelope.empty()) return envelope_command(root, envelope, eopt, env_cases, out, traces, jobs);
      return eval_command(eopt, out, format, !no_plots);
    }
    if (tune->parsed()) {
      if (targs.from.empty()) targs.from = "config/controller/tune_init/" + targs.name + ".yaml";
      if (targs.out.empty()) targs.out = "config/controller/" + targs.name + ".yaml";
      if (targs.search == "cmaes") {
        if (targs.envelope.empty()) throw config::ConfigError("tune --search cmaes needs --envelope FILE");
        return tune_envelope_command(root, targs);
      }
      return tune_command(root, targs);
    }
    if (margins->parsed()) return margins_command(root, margs);
    if (ssearch->parsed()) return schedule_search_command(root, sargs);
    if (docs->parsed()) return config_docs_command();
    return runtime::kExitOk;
  });
}
