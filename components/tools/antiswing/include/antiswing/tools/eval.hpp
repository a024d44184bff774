#pragma once
/// `antiswing eval` without its writers: loading the scenario, the vehicle and the
/// controller settings (every file checked against its schema), and running every
/// controller on every seed. The writers are in report.hpp.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "antiswing/control/factory.hpp"
#include "antiswing/simulator/scenario.hpp"
#include "antiswing/simulator/vehicle_params.hpp"
#include "antiswing/tools/graph_flight.hpp"
#include "antiswing/tools/report.hpp"

namespace antiswing::tools {

struct EvalOptions {
  std::filesystem::path root = ".";  ///< what relative paths below refer to
  std::filesystem::path scenario = "config/scenarios/hover_push_wind.yaml";
  std::vector<std::string> controllers;  ///< setting names: <config_dir>/<name>.yaml
  std::filesystem::path config_dir = "config/controller";
  int seeds = 20;
  std::uint64_t first_seed = 0;
  RunOptions run;  ///< controller rate and duration overrides, the graph flown
  /// Non-empty: every flight's bus traffic is written to <mcap_dir>/<controller>/seed_<k>.mcap.
  std::filesystem::path mcap_dir;
};

/// Everything an eval reads, validated.
struct EvalInputs {
  sim::Scenario scenario;
  sim::VehicleParams vehicle;
  std::vector<std::pair<std::string, control::ControllerConfig>> controllers;
};

/// The vehicle file a scenario names (relative to `root`), validated.
/// @throws config::ConfigError on a bad file.
sim::VehicleParams load_vehicle(const std::filesystem::path& root, const sim::Scenario& scenario);

/// Loads the scenario, its vehicle and every controller setting.
/// @throws config::ConfigError on a bad file.
EvalInputs load_eval_inputs(const EvalOptions& opt);

/// Runs every controller on seeds first_seed .. first_seed + seeds - 1, in that order;
/// `on_run(controller, seed, result)` sees every run as it finishes.
std::vector<ControllerRuns> run_eval(
    const EvalInputs& in, const EvalOptions& opt,
    const std::function<void(const std::string&, std::uint64_t, const RunResult&)>& on_run = {});

/// The EvalInfo of an eval (scenario name, flown duration, seeds).
EvalInfo eval_info(const EvalInputs& in, const EvalOptions& opt);

}  // namespace antiswing::tools
