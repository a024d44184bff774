// run_setup: what `antiswing launch` adds to a graph for one run (--scenario, --record), and the
// scenario facts it reads (duration, set-point, push).
#include "antiswing/launch/run_setup.hpp"
#include "antiswing/launch/supervisor.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <numbers>

namespace {

namespace fs = std::filesystem;
namespace launch = antiswing::launch;

class RunSetup : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("antiswing_run_setup_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "config" / "scenarios");
    write("config/sim.yaml", "scenario: config/scenarios/a.yaml\nbase_dir: \".\"\nrate_hz: 250.0\n");
    write("config/scenarios/a.yaml",
          "name: a\nduration: 12.5\nsetpoint:\n  p_WB: [0.5, -0.5, 1.5]\n  psi_deg: 90.0\n"
          "events:\n  - {kind: wind, t: 0.0}\n  - {kind: push, t: 3.0, duration: 0.25}\n");
    write("b.yaml", "name: b\nduration: 4.0\n");
    write("config/recording.yaml", "rate_hz: 500\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& rel, const std::string& text) { std::ofstream(dir_ / rel) << text; }
  launch::GraphSpec graph() const {
    launch::GraphSpec g;
    g.name = "t";
    launch::ComponentSpec sim;
    sim.name = "simulator";
    sim.kind = "simulator";
    sim.binary = "antiswing-simulator";
    sim.config = "config/sim.yaml";
    launch::ComponentSpec est;
    est.name = "estimator";
    est.kind = "estimator";
    est.binary = "antiswing-estimator";
    g.components = {sim, est};
    return g;
  }
  fs::path dir_;
};

TEST_F(RunSetup, TheGraphsScenarioIsTheSimulatorConfigs) {
  const auto f = launch::graph_scenario(graph(), dir_.string());
  EXPECT_EQ(f.name, "a");
  EXPECT_DOUBLE_EQ(f.duration_s, 12.5);
  EXPECT_DOUBLE_EQ(f.report.p_ref_W[0], 0.5);
  EXPECT_DOUBLE_EQ(f.report.p_ref_W[2], 1.5);
  EXPECT_NEAR(f.report.psi_ref, std::numbers::pi / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.report.push_t_s, 3.0);  // the first push, not the wind
  EXPECT_DOUBLE_EQ(f.report.push_duration_s, 0.25);
  launch::GraphSpec no_sim = graph();
  no_sim.components.erase(no_sim.components.begin());
  EXPECT_TRUE(launch::graph_scenario(no_sim, dir_.string()).file.empty());
}

TEST_F(RunSetup, ScenarioOverridesOnlyTheSimulatorsConfigInACopyUnderTheRunDir) {
  launch::RunSetup s{.root = dir_.string(),
                     .run_dir = (dir_ / "run").string(),
                     .scenario_file = (dir_ / "b.yaml").string(),
                     .recording = ""};
  const auto g = launch::prepare_graph(graph(), s);
  ASSERT_EQ(g.components.size(), 2u);  // no recorder asked for
  const auto& sim = g.components[0];
  EXPECT_EQ(sim.config, (dir_ / "run" / "config" / "config" / "sim.yaml").string());
  const YAML::Node n = YAML::LoadFile(sim.config);
  EXPECT_EQ(n["scenario"].as<std::string>(), (dir_ / "b.yaml").string());
  EXPECT_DOUBLE_EQ(n["rate_hz"].as<double>(), 250.0);  // the rest of the config is kept
  EXPECT_EQ(g.components[1].config, "");
  // The shipped config is untouched, and the prepared graph flies the new scenario.
  EXPECT_EQ(YAML::LoadFile((dir_ / "config/sim.yaml").string())["scenario"].as<std::string>(),
            "config/scenarios/a.yaml");
  EXPECT_DOUBLE_EQ(launch::graph_scenario(g, dir_.string()).duration_s, 4.0);
  s.scenario_file = (dir_ / "missing.yaml").string();
  EXPECT_THROW(launch::prepare_graph(graph(), s), antiswing::config::ConfigError);
}

TEST_F(RunSetup, RecordAddsARecorderThatStartsFirst) {
  const launch::RunSetup s{.root = dir_.string(),
                           .run_dir = (dir_ / "run").string(),
                           .scenario_file = "",
                           .recording = (dir_ / "run" / "run.mcap").string()};
  const auto g = launch::prepare_graph(graph(), s);
  ASSERT_EQ(g.components.size(), 3u);
  const auto& r = g.components.front();
  EXPECT_EQ(r.name, "recorder");
  EXPECT_EQ(r.kind, "recorder");
  EXPECT_EQ(r.binary, "antiswing-record");
  EXPECT_EQ(r.vendor, "cyclone");
  EXPECT_EQ(r.restart.policy, "ignore");
  EXPECT_EQ(r.args, (std::vector<std::string>{"--out", (dir_ / "run" / "run.mcap").string()}));
  EXPECT_EQ(launch::start_order(g, "t").front(), 0u);
  ASSERT_NE(launch::find_kind("recorder"), nullptr);  // a kind the graph checks know: Cyclone, ready by its line
  EXPECT_EQ(launch::find_kind("recorder")->vendor, "cyclone");
  EXPECT_EQ(launch::find_kind("recorder")->ready_stdout, "ready");
  EXPECT_THROW(launch::prepare_graph(g, s), antiswing::config::ConfigError);  // a second "recorder"
  // antiswing-record's DDS options belong to its subcommand: "record" comes right after the binary.
  const launch::SupervisorOptions opt{.root = "/r", .bin_dir = "/b", .run_dir = "/x", .domain = 7};
  EXPECT_EQ(launch::command_line(r, opt),
            (std::vector<std::string>{"/b/antiswing-record", "record", "--config", "/r/config/recording.yaml",
                                      "--domain", "7", "--out", (dir_ / "run" / "run.mcap").string()}));
  EXPECT_EQ(launch::command_line(g.components[1], opt),
            (std::vector<std::string>{"/b/antiswing-simulator", "--config", "/r/config/sim.yaml", "--domain", "7"}));
}

}  // namespace
