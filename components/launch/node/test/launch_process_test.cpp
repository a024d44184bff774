// antiswing-launch over real processes: antiswing-heartbeat stands in for the components
// (it publishes component/status under the name its config gives), so the supervisor's
// start order, readiness, logs, restart policies, control socket and exit codes are tested
// without the flight stack.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "child_process.hpp"
#include "process_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;

constexpr int kDomain = 95;

class Launch : public antiswing::testing::ProcessFixture {
 protected:
  /// A heartbeat component entry named `name`; its config file is written too.
  std::string component(const std::string& name, const std::string& extra = "") {
    write_file(name + ".yaml", "name: " + name + "\nrate_hz: 50\nstatus_period_s: 0.1\n");
    return "  - name: " + name + "\n    kind: heartbeat\n    binary: antiswing-heartbeat\n    config: " + name +
           ".yaml\n    ready_timeout_s: 20\n" + extra;
  }
  std::string graph(const std::string& components) {
    return write_file("graph.yaml", "name: test\ndescription: heartbeats\ncomponents:\n" + components);
  }
  std::vector<std::string> args(const std::string& graph_file, std::vector<std::string> more = {}) {
    std::vector<std::string> a{LAUNCH_BIN,  graph_file,
                               "--bin-dir", fs::path(HEARTBEAT_BIN).parent_path().string(),
                               "--root",    dir_.string(),
                               "--run-dir", (dir_ / "run").string(),
                               "--domain",  std::to_string(kDomain)};
    if (std::find(more.begin(), more.end(), "--record") == more.end()) a.emplace_back("--no-record");
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }
  /// `argv` without the binary (for expect_bad_input).
  static std::vector<std::string> tail(const std::vector<std::string>& argv) { return {argv.begin() + 1, argv.end()}; }
  /// The pid the launcher reported for `name`'s latest start.
  static pid_t pid_of(ChildProcess& launcher, const std::string& name) {
    const std::regex re("started " + name + " \\(pid ([0-9]+)\\)");
    pid_t pid = -1;
    const std::string& out = launcher.stdout_text();
    for (auto it = std::sregex_iterator(out.begin(), out.end(), re); it != std::sregex_iterator(); ++it) {
      pid = static_cast<pid_t>(std::stol((*it)[1]));
    }
    return pid;
  }
};

TEST_F(Launch, StartsInOrderWaitsForEachRunsForTheDurationAndStopsCleanly) {
  const std::string g = graph(component("hb_c", "    after: [hb_a]\n") + component("hb_a") + component("hb_b"));
  ChildProcess p(args(g, {"--duration", "2"}));
  const auto rc = p.wait_for_exit(60s);
  ASSERT_TRUE(rc.has_value()) << p.stdout_text();
  EXPECT_EQ(*rc, 0) << p.stdout_text() << p.stderr_text();
  const std::string& out = p.stdout_text();
  EXPECT_NE(out.find("all components are up"), std::string::npos) << out;
  // hb_a is up before hb_c starts (hb_c is after hb_a although first in the file).
  EXPECT_LT(out.find("hb_a is up"), out.find("started hb_c")) << out;
  EXPECT_NE(out.find("--duration 2 s reached"), std::string::npos) << out;
  // Logs: one file per component, the same lines prefixed on the launcher's stdout.
  for (const char* name : {"hb_a", "hb_b", "hb_c"}) {
    const fs::path log = dir_ / "run" / "logs" / (std::string(name) + ".log");
    ASSERT_TRUE(fs::exists(log)) << log;
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("ready"), std::string::npos) << name << ": " << text;
    EXPECT_NE(out.find(std::string("[") + name + "] ready"), std::string::npos) << out;
    EXPECT_NE(out.find(std::string("stopped ") + name + " (exit code 0)"), std::string::npos) << out;
  }
}

TEST_F(Launch, ARespawnComponentIsRestartedWithinItsLimitThenLeftStopped) {
  const std::string g =
      graph(component("hb_a") + component("hb_b", "    restart: {policy: respawn, max_restarts: 1, backoff_s: 0.2}\n"));
  ChildProcess p(args(g));
  ASSERT_TRUE(p.wait_for_stdout("all components are up", 60s)) << p.stdout_text() << p.stderr_text();
  const pid_t first = pid_of(p, "hb_b");
  ASSERT_GT(first, 0);
  ASSERT_EQ(::kill(first, SIGKILL), 0);
  ASSERT_TRUE(p.wait_for_stdout("respawn 1/1 in 0.2 s", 20s)) << p.stdout_text();
  ASSERT_TRUE(p.wait_for_stdout("killed by signal 9", 1s)) << p.stdout_text();
  // Respawned and up again.
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (pid_of(p, "hb_b") == first && std::chrono::steady_clock::now() < deadline) p.wait_for_stdout("\x01", 50ms);
  const pid_t second = pid_of(p, "hb_b");
  ASSERT_NE(second, first) << p.stdout_text();
  ASSERT_TRUE(p.wait_for_stdout("hb_b is up", 30s));
  ASSERT_EQ(::kill(second, SIGKILL), 0);
  ASSERT_TRUE(p.wait_for_stdout("respawn limit reached; it stays stopped", 20s)) << p.stdout_text();
  // The rest keeps running; a stop now is not clean (a component failed): exit 1.
  p.terminate();
  EXPECT_EQ(p.wait_for_exit(30s), 1) << p.stdout_text();
  EXPECT_NE(p.stdout_text().find("stopped hb_a (exit code 0)"), std::string::npos) << p.stdout_text();
}

TEST_F(Launch, AStopGraphComponentThatDiesStopsTheWholeGraph) {
  const std::string g = graph(component("hb_a") + component("hb_b", "    restart: {policy: stop_graph}\n"));
  ChildProcess p(args(g));
  ASSERT_TRUE(p.wait_for_stdout("all components are up", 60s)) << p.stdout_text() << p.stderr_text();
  ASSERT_EQ(::kill(pid_of(p, "hb_b"), SIGKILL), 0);
  const auto rc = p.wait_for_exit(30s);
  ASSERT_TRUE(rc.has_value()) << p.stdout_text();
  EXPECT_EQ(*rc, 1);
  EXPECT_NE(p.stdout_text().find("hb_b exited (killed by signal 9 (Killed)); its policy stops the graph"),
            std::string::npos)
      << p.stdout_text();
  EXPECT_NE(p.stdout_text().find("stopped hb_a (exit code 0)"), std::string::npos) << p.stdout_text();
}

TEST_F(Launch, RestartThroughTheControlSocketStopsAndStartsOneComponent) {
  const std::string g = graph(component("hb_a") + component("hb_b"));
  ChildProcess p(args(g));
  ASSERT_TRUE(p.wait_for_stdout("all components are up", 60s)) << p.stdout_text() << p.stderr_text();
  const pid_t a = pid_of(p, "hb_a");
  const pid_t b = pid_of(p, "hb_b");
  ChildProcess r({LAUNCH_BIN, "restart", "hb_a", "--run-dir", (dir_ / "run").string()});
  EXPECT_EQ(r.wait_for_exit(60s), 0) << r.stdout_text() << r.stderr_text();
  EXPECT_NE(r.stdout_text().find("ok: hb_a restarted and up"), std::string::npos) << r.stdout_text();
  EXPECT_NE(pid_of(p, "hb_a"), a);
  EXPECT_EQ(pid_of(p, "hb_b"), b);
  ChildProcess bad({LAUNCH_BIN, "restart", "nobody", "--run-dir", (dir_ / "run").string()});
  EXPECT_EQ(bad.wait_for_exit(60s), 1) << bad.stdout_text();
  p.terminate();
  EXPECT_EQ(p.wait_for_exit(30s), 0) << p.stdout_text();
}

TEST_F(Launch, RecordStartsTheRecorderFirstWaitsForItsReadyLineAndStopsItLast) {
  const std::string g = graph(component("hb_a") + component("hb_b"));
  ChildProcess p(args(g, {"--record", (dir_ / "rec").string(), "--duration", "1"}));
  const auto rc = p.wait_for_exit(60s);
  ASSERT_TRUE(rc.has_value()) << p.stdout_text();
  EXPECT_EQ(*rc, 0) << p.stdout_text() << p.stderr_text();
  const std::string& out = p.stdout_text();
  EXPECT_NE(out.find("started recorder (pid"), std::string::npos) << out;
  EXPECT_NE(out.find("antiswing-record record --domain 95 --out "), std::string::npos) << out;  // subcommand first
  EXPECT_LT(out.find("recorder is up"), out.find("started hb_a")) << out;
  EXPECT_LT(out.find("stopped hb_a (exit code 0)"), out.find("stopped recorder (exit code 0)")) << out;
  const fs::path file = dir_ / "rec" / "run.mcap";  // <record dir>/<run dir name>.mcap
  EXPECT_TRUE(fs::exists(file)) << out;
  EXPECT_GT(fs::file_size(file), 100u);
  EXPECT_NE(out.find("antiswing-launch: recording " + file.string()), std::string::npos) << out;
}

TEST_F(Launch, SwapReplacesOnlyTheComponentsThatDifferAndKeepsTheOthersRunning) {
  const std::string g = graph(component("hb_a") + component("hb_b"));
  // The second graph: hb_b with another config, hb_c new, hb_a identical.
  write_file("hb_b2.yaml", "name: hb_b\nrate_hz: 20\nstatus_period_s: 0.1\n");
  const std::string next = write_file(
      "next.yaml", "name: next\ncomponents:\n" + component("hb_a") + component("hb_c") +
                       "  - name: hb_b\n    kind: heartbeat\n    binary: antiswing-heartbeat\n    config: hb_b2.yaml\n"
                       "    after: [hb_c]\n");
  ChildProcess p(args(g));
  ASSERT_TRUE(p.wait_for_stdout("all components are up", 60s)) << p.stdout_text() << p.stderr_text();
  const pid_t a = pid_of(p, "hb_a");
  const pid_t b = pid_of(p, "hb_b");
  ChildProcess s({LAUNCH_BIN, "swap", next, "--run-dir", (dir_ / "run").string()});
  EXPECT_EQ(s.wait_for_exit(60s), 0) << s.stdout_text() << s.stderr_text();
  EXPECT_NE(s.stdout_text().find("ok: swapped to 'next': stopped [hb_b], started [hb_c, hb_b], kept [hb_a]"),
            std::string::npos)
      << s.stdout_text();
  EXPECT_EQ(pid_of(p, "hb_a"), a);
  EXPECT_NE(pid_of(p, "hb_b"), b);
  EXPECT_LT(p.stdout_text().find("hb_c is up"), p.stdout_text().rfind("started hb_b")) << p.stdout_text();
  // A bad graph is refused with its one line, and the running graph is untouched.
  const std::string bad = write_file("bad.yaml", "name: bad\ncomponents: []\n");
  ChildProcess r({LAUNCH_BIN, "swap", bad, "--run-dir", (dir_ / "run").string()});
  EXPECT_EQ(r.wait_for_exit(60s), 1);
  EXPECT_NE(r.stdout_text().find("error: swap refused: "), std::string::npos) << r.stdout_text();
  EXPECT_EQ(pid_of(p, "hb_a"), a);
  p.terminate();
  EXPECT_EQ(p.wait_for_exit(30s), 0) << p.stdout_text();
  EXPECT_NE(p.stdout_text().find("stopped hb_c (exit code 0)"), std::string::npos) << p.stdout_text();
}

TEST_F(Launch, AComponentThatNeverComesUpFailsTheStartAndStopsTheOthers) {
  // hb_b reports itself as "other", so no heartbeat named hb_b ever arrives.
  write_file("hb_b.yaml", "name: other\nrate_hz: 50\nstatus_period_s: 0.1\n");
  std::string b =
      "  - name: hb_b\n    kind: heartbeat\n    binary: antiswing-heartbeat\n    config: hb_b.yaml\n"
      "    ready_timeout_s: 2\n    after: [hb_a]\n";
  const std::string g = graph(component("hb_a") + b);
  ChildProcess p(args(g));
  const auto rc = p.wait_for_exit(60s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1);
  EXPECT_NE(p.stdout_text().find("hb_b did not publish component/status within 2 s"), std::string::npos)
      << p.stdout_text();
  EXPECT_NE(p.stdout_text().find("stopped hb_a"), std::string::npos) << p.stdout_text();
}

TEST_F(Launch, DryRunPrintsThePlanAndStartsNothing) {
  const std::string g = graph(component("hb_a") + component("hb_b", "    after: [hb_a]\n"));
  ChildProcess p(args(g, {"--dry-run"}));
  EXPECT_EQ(p.wait_for_exit(20s), 0) << p.stderr_text();
  EXPECT_NE(p.stdout_text().find(" 1. hb_a"), std::string::npos) << p.stdout_text();
  EXPECT_NE(p.stdout_text().find(" 2. hb_b"), std::string::npos) << p.stdout_text();
  EXPECT_EQ(p.stdout_text().find("started"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(Launch, BadGraphsExitTwoWithOneLineAndStartNothing) {
  const std::string unknown_key = graph(component("hb_a", "    colour: blue\n"));
  expect_bad_input(LAUNCH_BIN, tail(args(unknown_key)), {"graph.yaml", "key 'components[0].colour'"});
  EXPECT_FALSE(fs::exists(dir_ / "run"));
  const std::string missing = write_file("missing.yaml",
                                         "name: t\ncomponents:\n  - name: x\n    kind: heartbeat\n"
                                         "    binary: antiswing-no-such-binary\n");
  expect_bad_input(LAUNCH_BIN, tail(args(missing)),
                   {"key 'components[0].binary': value 'antiswing-no-such-binary': expected an existing executable"});
  const std::string cycle = graph(component("hb_a", "    after: [hb_b]\n") + component("hb_b", "    after: [hb_a]\n"));
  expect_bad_input(LAUNCH_BIN, tail(args(cycle)), {"expected no cycle in the start order", "hb_a -> hb_b -> hb_a"});
  const std::string vendor = graph(component("hb_a", "    vendor: cyclone\n"));
  expect_bad_input(LAUNCH_BIN, tail(args(vendor)), {"key 'components[0].vendor': value 'cyclone': expected 'fastdds'"});
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

}  // namespace
