#include "antiswing/launch/graph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "antiswing/config/schema.hpp"

namespace antiswing::launch {
namespace {

namespace fs = std::filesystem;

std::string shipped(const std::string& name) { return std::string(ANTISWING_SOURCE_DIR) + "/deploy/graphs/" + name; }

const BinaryExists kAllExist = [](const ComponentSpec&) { return true; };

/// A graph file in a temporary directory, removed at the end of the test.
class GraphFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("antiswing_graph_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text) {
    std::string path = (dir_ / "graph.yaml").string();
    std::ofstream(path) << text;
    return path;
  }
  /// The one-line error of loading and checking `text`, or "" if it is accepted.
  std::string error_of(const std::string& text, const BinaryExists& exists = kAllExist) {
    const std::string path = write(text);
    try {
      check_graph(load_graph(path), path, exists);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

/// The shipped sim.yaml as text, for mutations. Its components: 0 safety_monitor, 1 mixer,
/// 2 simulator, 3 mocap_bridge, 4 swing_sensor, 5 estimator, 6 controller.
std::string sim_text() {
  std::ifstream in(shipped("sim.yaml"));
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void replace(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

const std::string kControllerRt = "realtime: {scheduler: fifo, priority: 58, lock_memory: true}";

std::size_t position(const std::vector<std::size_t>& order, const GraphSpec& g, const std::string& name) {
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (g.components[order[k]].name == name) return k;
  }
  ADD_FAILURE() << name << " not in the order";
  return order.size();
}

TEST(ShippedGraphs, EveryGraphFileIsValidAndCompleteApartFromBinaries) {
  for (const char* name : {"sim.yaml", "vehicle.yaml", "hil.yaml"}) {
    const GraphSpec g = load_graph(shipped(name));
    EXPECT_NO_THROW(check_graph(g, shipped(name), kAllExist)) << name;
  }
}

TEST(ShippedGraphs, SimAndVehicleDifferOnlyInTheSimulatorAndTheHardwareFacingComponents) {
  const GraphSpec sim = load_graph(shipped("sim.yaml"));
  const GraphSpec vehicle = load_graph(shipped("vehicle.yaml"));
  const GraphDiff d = diff_graphs(sim, vehicle);
  std::vector<std::string> keep = d.keep;
  std::sort(keep.begin(), keep.end());
  EXPECT_EQ(keep, (std::vector<std::string>{"controller", "estimator", "safety_monitor"}));
  std::vector<std::string> stop = d.stop;
  std::sort(stop.begin(), stop.end());
  EXPECT_EQ(stop, (std::vector<std::string>{"mixer", "mocap_bridge", "simulator", "swing_sensor"}));
  std::vector<std::string> start = d.start;
  std::sort(start.begin(), start.end());
  EXPECT_EQ(start, (std::vector<std::string>{"imu", "mixer", "mocap_bridge", "swing_sensor"}));
}

TEST(ShippedGraphs, StartOrderPutsTheMonitorAndMixerFirstAndTheControllerLast) {
  const GraphSpec g = load_graph(shipped("sim.yaml"));
  const auto order = start_order(g, shipped("sim.yaml"));
  ASSERT_EQ(order.size(), g.components.size());
  EXPECT_LT(position(order, g, "safety_monitor"), position(order, g, "mixer"));
  EXPECT_LT(position(order, g, "mixer"), position(order, g, "simulator"));
  EXPECT_LT(position(order, g, "estimator"), position(order, g, "controller"));
  EXPECT_EQ(position(order, g, "controller"), order.size() - 1);
}

TEST_F(GraphFile, AValidGraphIsAcceptedWithItsDefaults) {
  EXPECT_EQ(error_of(sim_text()), "");
  const GraphSpec g = load_graph(write(sim_text()));
  ASSERT_EQ(g.components.size(), 7u);
  EXPECT_EQ(g.components[6].after, (std::vector<std::string>{"estimator"}));
  EXPECT_EQ(g.components[6].vendor, "fastdds");
  EXPECT_EQ(g.components[6].restart.policy, "respawn");
  EXPECT_EQ(g.components[6].restart.max_restarts, 3);
  EXPECT_EQ(g.components[0].vendor, "cyclone");
}

TEST_F(GraphFile, TheOrderFollowsAfterEvenAgainstFileOrder) {
  // The controller first in the file, after the mixer by its `after`.
  const std::string path = write(R"(name: g
components:
  - name: controller
    kind: controller
    binary: c
    after: [mixer]
  - name: mixer
    kind: mixer
    binary: m
    restart: {policy: stop_graph}
)");
  const GraphSpec g = load_graph(path);
  EXPECT_EQ(start_order(g, path), (std::vector<std::size_t>{1, 0}));
}

TEST_F(GraphFile, AnUnknownKeyIsOneLineNamingIt) {
  std::string text = sim_text();
  text += "    colour: blue\n";
  const std::string e = error_of(text);
  EXPECT_NE(e.find("key 'components[6].colour': value 'blue': expected a known key"), std::string::npos) << e;
  EXPECT_NE(e.find("graph.yaml"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST_F(GraphFile, AMissingBinaryIsRejected) {
  const std::string e = error_of(sim_text(), [](const ComponentSpec& c) { return c.name != "controller"; });
  EXPECT_NE(e.find("key 'components[6].binary': value 'antiswing-controller': expected an existing executable"),
            std::string::npos)
      << e;
}

TEST_F(GraphFile, ASubscribedTopicWithNoPublisherIsRejected) {
  // Without the estimator nobody publishes vehicle/state.
  std::string text = sim_text();
  const auto from = text.find("  - name: estimator");
  const auto to = text.find("  - name: controller");
  text.erase(from, to - from);
  replace(text, "after: [estimator]", "after: [mixer]");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("expected a publisher of 'vehicle/state' in the graph"), std::string::npos) << e;
}

TEST_F(GraphFile, ACycleInStartOrderIsRejectedAndNamed) {
  std::string text = sim_text();
  replace(text, "after: [safety_monitor]", "after: [controller]");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("expected no cycle in the start order"), std::string::npos) << e;
  EXPECT_NE(e.find("mixer -> controller -> estimator -> mocap_bridge -> simulator -> mixer"), std::string::npos) << e;
}

TEST_F(GraphFile, AVendorMismatchIsRejected) {
  std::string text = sim_text();
  replace(text, "    binary: antiswing-mixer\n", "    binary: antiswing-mixer\n    vendor: cyclone\n");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("key 'components[1].vendor': value 'cyclone': expected 'fastdds'"), std::string::npos) << e;
}

TEST_F(GraphFile, ASafetyCriticalComponentMustStopTheGraph) {
  std::string text = sim_text();
  replace(text, "{policy: stop_graph}", "{policy: respawn}");  // the safety monitor's
  const std::string e = error_of(text);
  EXPECT_NE(e.find("key 'components[0].restart.policy': value 'respawn': expected 'stop_graph'"), std::string::npos)
      << e;
}

TEST_F(GraphFile, DuplicateNamesUnknownAfterAndUnknownKindsAreRejected) {
  std::string dup = sim_text();
  replace(dup, "name: controller", "name: mixer");
  EXPECT_NE(error_of(dup).find("key 'components[6].name': value 'mixer': expected a name used once"), std::string::npos)
      << error_of(dup);

  std::string after = sim_text();
  replace(after, "after: [estimator]", "after: [estimatr]");
  EXPECT_NE(error_of(after).find("key 'components[6].after[0]': value 'estimatr'"), std::string::npos)
      << error_of(after);

  std::string kind = sim_text();
  replace(kind, "kind: controller", "kind: autopilot");
  EXPECT_NE(error_of(kind).find("key 'components[6].kind': value 'autopilot': expected one of {"), std::string::npos)
      << error_of(kind);
}

TEST_F(GraphFile, RealtimeSettingsAreCheckedAgainstTheScheduler) {
  std::string text = sim_text();
  replace(text, kControllerRt, "realtime: {scheduler: fifo, priority: 0}");
  EXPECT_NE(error_of(text).find("key 'components[6].realtime.priority': value '0': expected 1..99"), std::string::npos)
      << error_of(text);
  std::string other = sim_text();
  replace(other, kControllerRt, "realtime: {scheduler: other, priority: 10}");
  EXPECT_NE(error_of(other).find("expected 0 with scheduler other"), std::string::npos) << error_of(other);
  std::string cpus = sim_text();
  replace(cpus, kControllerRt, "realtime: {cpus: [0.5]}");
  EXPECT_NE(error_of(cpus).find("expected a CPU index"), std::string::npos) << error_of(cpus);
  std::string sched = sim_text();
  replace(sched, kControllerRt, "realtime: {scheduler: deadline}");
  EXPECT_NE(error_of(sched).find("key 'components[6].realtime.scheduler': value 'deadline'"), std::string::npos)
      << error_of(sched);
}

TEST_F(GraphFile, AnEmptyGraphIsRejected) {
  EXPECT_NE(error_of("name: g\ncomponents: []\n").find("expected at least one component"), std::string::npos);
}

TEST(Plan, DescribesEveryComponentInStartOrderAndTheTopicLinks) {
  const GraphSpec g = load_graph(shipped("sim.yaml"));
  const std::string plan = describe_plan(g, shipped("sim.yaml"));
  EXPECT_NE(plan.find(" 1. safety_monitor"), std::string::npos) << plan;
  EXPECT_NE(plan.find("antiswing-controller --config config/controller_node.yaml"), std::string::npos) << plan;
  EXPECT_NE(plan.find("fifo 58 mlockall"), std::string::npos) << plan;
  EXPECT_NE(plan.find("vehicle/state"), std::string::npos) << plan;
  EXPECT_NE(plan.find("vehicle/state          estimator -> "), std::string::npos) << plan;
  EXPECT_NE(plan.find("setpoint               (outside the graph)"), std::string::npos) << plan;
  EXPECT_LT(plan.find("safety_monitor"), plan.find("controller "));
}

TEST(Kinds, EveryKindPublishesItsHeartbeatAndTheSafetyCriticalOnesAreMixerAndMonitor) {
  for (const auto& k : component_kinds()) {
    // The recorder is an observer: no heartbeat, it is up when it prints its ready line.
    if (k.kind == "recorder") {
      EXPECT_FALSE(k.ready_stdout.empty());
    } else {
      EXPECT_NE(std::find(k.publishes.begin(), k.publishes.end(), "component/status"), k.publishes.end()) << k.kind;
    }
    EXPECT_EQ(k.safety_critical, k.kind == "mixer" || k.kind == "safety_monitor") << k.kind;
  }
  EXPECT_EQ(find_kind("nope"), nullptr);
  ASSERT_NE(find_kind("safety_monitor"), nullptr);
  EXPECT_EQ(find_kind("safety_monitor")->vendor, "cyclone");
}

}  // namespace
}  // namespace antiswing::launch

namespace antiswing::launch {
namespace {

TEST_F(GraphFile, AfterMustBeAListOfNames) {
  std::string text = sim_text();
  replace(text, "after: [estimator]", "after: estimator");
  EXPECT_NE(error_of(text).find("key 'components[6].after': value 'estimator': expected a list of strings"),
            std::string::npos)
      << error_of(text);
  std::string nested = sim_text();
  replace(nested, "after: [estimator]", "after: [[estimator]]");
  EXPECT_NE(error_of(nested).find("key 'components[6].after[0]': value '<list>': expected a string"), std::string::npos)
      << error_of(nested);
}

}  // namespace
}  // namespace antiswing::launch

#include <sstream>

#include "antiswing/config/yaml_writer.hpp"

namespace antiswing::launch {
namespace {

TEST_F(GraphFile, AGraphWrittenAsYamlLoadsBackTheSame) {
  GraphSpec g = load_graph(shipped("sim.yaml"));
  g.components[6].args = {"--log-level", "debug", "it's \"quoted\""};
  std::ostringstream os;
  config::write_yaml(os, g);
  const GraphSpec back = load_graph(write(os.str()));
  ASSERT_EQ(back.components.size(), g.components.size());
  for (std::size_t i = 0; i < g.components.size(); ++i) {
    EXPECT_EQ(back.components[i].name, g.components[i].name);
    EXPECT_EQ(back.components[i].after, g.components[i].after) << i;
    EXPECT_EQ(back.components[i].args, g.components[i].args) << i;
    EXPECT_EQ(back.components[i].realtime.cpus, g.components[i].realtime.cpus) << i;
  }
  EXPECT_TRUE(diff_graphs(g, back).stop.empty());
}

}  // namespace
}  // namespace antiswing::launch

namespace antiswing::launch {
namespace {

TEST_F(GraphFile, LatenciesAreOptionalPerTopicAndChecked) {
  EXPECT_TRUE(load_graph(write(sim_text())).latencies.empty());
  const std::string ok = sim_text() + "latencies:\n  - {topic: vehicle/state, latency_s: 0.004}\n";
  const GraphSpec g = load_graph(write(ok));
  ASSERT_EQ(g.latencies.size(), 1u);
  EXPECT_EQ(g.latencies[0].topic, "vehicle/state");
  EXPECT_DOUBLE_EQ(g.latencies[0].latency_s, 0.004);
  EXPECT_EQ(error_of(ok), "");
  const std::string e1 = error_of(sim_text() + "latencies:\n  - {topic: no/such, latency_s: 0.004}\n");
  EXPECT_NE(e1.find("key 'latencies[0].topic': value 'no/such': expected a topic a component of the graph publishes"),
            std::string::npos)
      << e1;
  const std::string e2 = error_of(sim_text() +
                                  "latencies:\n  - {topic: vehicle/state, latency_s: 0.004}\n"
                                  "  - {topic: vehicle/state, latency_s: 0.002}\n");
  EXPECT_NE(e2.find("expected each topic once in latencies"), std::string::npos) << e2;
  const std::string e3 = error_of(sim_text() + "latencies:\n  - {topic: vehicle/state, latency_s: -1}\n");
  EXPECT_NE(e3.find("latency_s"), std::string::npos) << e3;
}

}  // namespace
}  // namespace antiswing::launch
