#include "antiswing/tools/eval.hpp"

#include "antiswing/config/yaml_loader.hpp"

namespace antiswing::tools {

sim::VehicleParams load_vehicle(const std::filesystem::path& root, const sim::Scenario& scenario) {
  auto v = config::load_file<sim::VehicleParams>(root / scenario.vehicle);
  v.check();
  return v;
}

EvalInputs load_eval_inputs(const EvalOptions& opt) {
  EvalInputs in;
  in.scenario = config::load_file<sim::Scenario>(opt.root / opt.scenario);
  in.scenario.check();
  in.vehicle = load_vehicle(opt.root, in.scenario);
  for (const auto& name : opt.controllers)
    in.controllers.emplace_back(
        name, config::load_file<control::ControllerConfig>(opt.root / opt.config_dir / (name + ".yaml")));
  return in;
}

std::vector<ControllerRuns> run_eval(
    const EvalInputs& in, const EvalOptions& opt,
    const std::function<void(const std::string&, std::uint64_t, const RunResult&)>& on_run) {
  std::vector<ControllerRuns> all;
  for (const auto& [name, cfg] : in.controllers) {
    ControllerRuns cr{name, {}};
    for (int k = 0; k < opt.seeds; ++k) {
      const std::uint64_t seed = opt.first_seed + static_cast<std::uint64_t>(k);
      RunOptions ro = opt.run;
      if (!opt.mcap_dir.empty()) {
        std::filesystem::create_directories(opt.mcap_dir / name);
        ro.mcap = opt.mcap_dir / name / ("seed_" + std::to_string(seed) + ".mcap");
      }
      const RunResult r = run_closed_loop(in.vehicle, in.scenario, name, cfg, seed, ro);
      if (on_run) on_run(name, seed, r);
      cr.runs.push_back(r.metrics);
    }
    all.push_back(std::move(cr));
  }
  return all;
}

EvalInfo eval_info(const EvalInputs& in, const EvalOptions& opt) {
  return {in.scenario.name, opt.run.duration > 0 ? opt.run.duration : in.scenario.duration, opt.seeds, opt.first_seed};
}

}  // namespace antiswing::tools
