/// `antiswing`: the project's command-line tool.
///   antiswing [--root DIR] eval --scenario S --controller NAME [--controller NAME ...] --seeds N --out DIR
///   antiswing [--root DIR] tune --controller NAME --scenario S --budget N --seeds K --out FILE
///   antiswing config-docs
/// Paths are relative to --root (default: the current directory, the repository root);
/// --root and --log-level are accepted before or after the subcommand. Exit codes as every
/// antiswing process (docs/runtime.md): 2 with one line on a bad command line or config file.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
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
#include "antiswing/tools/eval.hpp"
#include "antiswing/tools/report.hpp"
#include "antiswing/tools/tune.hpp"

namespace fs = std::filesystem;
using namespace antiswing;

namespace {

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

struct TuneArgs {
  std::string name, scenario = "config/scenarios/tune_push.yaml", from, out;
  int budget = 200, seeds = tools::kDefaultTuningSeeds;
  std::uint64_t rng_seed = 1;
  double rate = 0.0;
  std::vector<double> also_rates;
};

int tune_command(const fs::path& root, const TuneArgs& a) {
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
  };
  write(a.out, best, "");
  if (a.name == "anti_swing") {
    // The ablation names the tuned file as its base and overrides one key (docs/config.md).
    const fs::path out(a.out);
    std::ofstream os(root / out.parent_path() / "anti_swing_no_gamma.yaml");
    os << "# anti_swing_no_gamma: the anti_swing gains with gamma held at 0 (the thesis' gamma ablation),\n"
       << "# written by antiswing tune --controller anti_swing: every key from the base, only use_gamma differs.\n"
       << "base: " << out.filename().string() << "\nanti_swing:\n  use_gamma: false\n";
  }
  std::cout << fmt::format("{}: cost {:.4f} -> {:.4f} in {} evaluations; wrote {}\n", a.name, res.initial_cost,
                           res.best_cost, res.evaluations, a.out);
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
  section("Vehicle (sim::VehicleParams, simulator helper)", "config/vehicle/*.yaml", sim::VehicleParams{});
  section("Scenario (sim::Scenario, simulator helper)", "config/scenarios/*.yaml", sim::Scenario{});
  return runtime::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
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
  eval->add_option("--config-dir", config_dir, "directory of the controller YAML files");
  eval->add_option("--seeds", eopt.seeds, "number of seeds")->check(CLI::Range(1, 10000));
  eval->add_option("--first-seed", eopt.first_seed, "first seed");
  eval->add_option("--out", out, "output directory");
  eval->add_option("--format", format, "table or json")->check(CLI::IsMember({"table", "json"}));
  eval->add_option("--rate", eopt.run.controller_rate_hz,
                   "controller rate, Hz (default: the controller config's rate_hz)");
  eval->add_option("--duration", eopt.run.duration, "override the scenario duration, s");
  eval->add_flag("--no-plots", no_plots, "do not call gnuplot");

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
  tune->add_option("--rate", targs.rate, "controller rate, Hz (default: config); written as rate_hz");
  tune->add_option("--also-rate", targs.also_rates,
                   "also run every candidate at this controller rate, Hz (repeatable; cost = mean over all rates)")
      ->check(CLI::Range(1.0, 1000.0));
  tune->add_option("--out", targs.out, "output YAML (default config/controller/<name>.yaml)");

  auto* docs = app.add_subcommand("config-docs", "print the key tables of every config struct");
  return runtime::run_main("antiswing", app, argc, argv, [&] {
    if (eval->parsed()) {
      eopt.root = root;
      eopt.scenario = scenario;
      eopt.config_dir = config_dir;
      return eval_command(eopt, out, format, !no_plots);
    }
    if (tune->parsed()) {
      if (targs.from.empty()) targs.from = "config/controller/tune_init/" + targs.name + ".yaml";
      if (targs.out.empty()) targs.out = "config/controller/" + targs.name + ".yaml";
      return tune_command(root, targs);
    }
    if (docs->parsed()) return config_docs_command();
    return runtime::kExitOk;
  });
}
