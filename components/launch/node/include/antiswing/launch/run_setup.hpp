#pragma once
/// What `antiswing launch` adds to a graph file for one run (docs/graph.md):
/// - `--scenario FILE`: every simulator of the graph gets a copy of its config with
///   `scenario:` replaced, written under <run-dir>/config/ (the graph file and the shipped
///   config stay untouched);
/// - `--record` (on by default): an `antiswing-record record --out <dir>/<run>.mcap` member
///   (config: root/config/recording.yaml if it exists, else its defaults)
///   named "recorder", started first and stopped last, so it records the whole run.
/// And what the run's figures need from the scenario: its duration, set-point and push.
#include <string>

#include "antiswing/launch/flight_report.hpp"
#include "antiswing/launch/graph.hpp"

namespace antiswing::launch {

struct RunSetup {
  std::string root;                                       ///< the components' working directory (repository root)
  std::string run_dir;                                    ///< where derived configs go (<run_dir>/config/...)
  std::string scenario_file;                              ///< --scenario, "" = the simulator config's own
  std::string recording = "";                             ///< the MCAP file to record to, "" = no recorder
  std::string recorder_config = "config/recording.yaml";  ///< relative to root
};

/// The graph as this run starts it. Throws config::ConfigError (one line) for a scenario or
/// simulator config that cannot be read, or a component already named "recorder".
GraphSpec prepare_graph(GraphSpec g, const RunSetup& setup);

/// The scenario facts the launcher uses.
struct ScenarioFacts {
  std::string file;            ///< resolved path, "" if the graph has no simulator
  std::string name;            ///< scenario name
  double duration_s = 0;       ///< the scenario's duration, s
  FlightReportOptions report;  ///< set-point, yaw and first push
};

/// The scenario the (prepared) graph's first simulator flies: its config's `scenario` key
/// (default config/scenarios/hover_push_wind.yaml), relative to its `base_dir`, relative to
/// root. An empty `file` if the graph has no simulator. Throws config::ConfigError for a
/// file that cannot be read.
ScenarioFacts graph_scenario(const GraphSpec& g, const std::string& root);

/// The facts of one scenario file.
ScenarioFacts read_scenario(const std::string& file);

}  // namespace antiswing::launch
