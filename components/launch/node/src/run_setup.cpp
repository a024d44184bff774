#include "antiswing/launch/run_setup.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <fmt/format.h>

#include "antiswing/config/schema.hpp"

namespace antiswing::launch {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;

constexpr const char* kDefaultScenario = "config/scenarios/hover_push_wind.yaml";

fs::path under(const std::string& root, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() || root.empty() ? path : fs::path(root) / path;
}

YAML::Node load_yaml(const fs::path& file, const std::string& what) {
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}: key '<file>': value '{}': expected a readable YAML {} ({})", file.string(),
                                  file.string(), what, e.what()));
  }
}

}  // namespace

GraphSpec prepare_graph(GraphSpec g, const RunSetup& setup) {
  if (!setup.scenario_file.empty()) {
    const fs::path scenario = fs::absolute(setup.scenario_file);
    if (!fs::is_regular_file(scenario)) {
      throw ConfigError(
          fmt::format("<command line>: key '--scenario': value '{}': expected a scenario file", setup.scenario_file));
    }
    for (auto& c : g.components) {
      if (c.kind != "simulator") continue;
      YAML::Node node = c.config.empty() ? YAML::Node(YAML::NodeType::Map)
                                         : load_yaml(under(setup.root, c.config), "simulator config");
      node["scenario"] = scenario.string();
      const fs::path rel = c.config.empty() ? fs::path(c.name + ".yaml") : fs::path(c.config).relative_path();
      const fs::path out = fs::absolute(fs::path(setup.run_dir) / "config" / rel);
      fs::create_directories(out.parent_path());
      std::ofstream(out) << "# " << (c.config.empty() ? "<defaults>" : c.config) << " with the scenario of --scenario\n"
                         << node << "\n";
      c.config = out.string();
    }
  }
  if (!setup.recording.empty()) {
    for (const auto& c : g.components) {
      if (c.name == "recorder") {
        throw ConfigError(
            "<graph>: key 'components[].name': value 'recorder': expected another name with --record "
            "(the launcher's recorder is named recorder; or run with --no-record)");
      }
    }
    ComponentSpec rec;
    rec.name = "recorder";
    rec.kind = "recorder";
    rec.binary = "antiswing-record";
    // The shipped recorder config if the root has one (a test root may not): else its defaults.
    rec.config = fs::exists(under(setup.root, setup.recorder_config)) ? setup.recorder_config : "";
    rec.args = {"--out", fs::absolute(setup.recording).string()};
    rec.vendor = "cyclone";
    rec.restart.policy = "ignore";  // a recorder that dies is reported, not restarted over its own file
    g.components.insert(g.components.begin(), rec);
  }
  return g;
}

ScenarioFacts read_scenario(const std::string& file) {
  const YAML::Node n = load_yaml(file, "scenario");
  ScenarioFacts f;
  f.file = file;
  try {
    f.name = n["name"] ? n["name"].as<std::string>() : fs::path(file).stem().string();
    f.duration_s = n["duration"] ? n["duration"].as<double>() : 0.0;
    if (const YAML::Node sp = n["setpoint"]) {
      if (sp["p_WB"]) {
        for (std::size_t i = 0; i < 3; ++i) f.report.p_ref_W[i] = sp["p_WB"][i].as<double>();
      }
      if (sp["psi_deg"]) f.report.psi_ref = sp["psi_deg"].as<double>() * std::numbers::pi / 180.0;
    }
    if (const YAML::Node ev = n["events"]) {
      for (const auto& e : ev) {
        if (e["kind"] && e["kind"].as<std::string>() == "push") {
          f.report.push_t_s = e["t"].as<double>();
          f.report.push_duration_s = e["duration"] ? e["duration"].as<double>() : 0.0;
          break;
        }
      }
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}: key '<scenario>': value '?': expected a scenario file (docs/simulator.md): {}",
                                  file, e.what()));
  }
  return f;
}

ScenarioFacts graph_scenario(const GraphSpec& g, const std::string& root) {
  for (const auto& c : g.components) {
    if (c.kind != "simulator") continue;
    std::string scenario = kDefaultScenario, base_dir = ".";
    if (!c.config.empty()) {
      const YAML::Node n = load_yaml(under(root, c.config), "simulator config");
      if (n["scenario"]) scenario = n["scenario"].as<std::string>();
      if (n["base_dir"]) base_dir = n["base_dir"].as<std::string>();
    }
    const fs::path p(scenario);
    return read_scenario((p.is_absolute() ? p : under(root, base_dir) / p).lexically_normal().string());
  }
  return {};
}

}  // namespace antiswing::launch
