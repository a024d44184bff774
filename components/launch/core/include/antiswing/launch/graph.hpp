#pragma once
/// The graph file (deploy/graphs/*.yaml, docs/graph.md): the single description of a flight.
/// Which processes run, with which binary, config, arguments, DDS vendor, restart policy and
/// real-time settings, and in which start order. Pure: parsing and checks only, no process
/// is started here (the launcher does that, components/launch/node).
///
///   GraphSpec g = load_graph("deploy/graphs/sim.yaml");   // throws config::ConfigError
///   check_graph(g, "deploy/graphs/sim.yaml", exists);      // throws config::ConfigError
///   for (std::size_t i : start_order(g, file)) ...          // dependency order
///
/// Every error is a config::ConfigError whose message is one line naming the file, the key,
/// the value and what was expected (the launcher exits 2 with it, nothing started).
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "antiswing/config/schema.hpp"

namespace antiswing::launch {

/// What the launcher does when a component exits on its own.
struct RestartPolicy {
  /// "respawn" (start it again, at most max_restarts times, with backoff), "stop_graph"
  /// (stop every component: the safety-critical ones), "ignore" (leave it stopped).
  std::string policy = "respawn";
  std::int64_t max_restarts = 3;  ///< respawns allowed over the run
  double backoff_s = 0.5;         ///< delay before the first respawn, s; doubles each time
  double backoff_max_s = 8.0;     ///< upper limit of the delay, s
};
void visit_config(config::Visitor& v, RestartPolicy& r);

/// Real-time settings the launcher requests for a component (applied where permitted,
/// reported where not).
struct RealtimeSpec {
  std::string scheduler = "other";  ///< "other" (SCHED_OTHER), "fifo" (SCHED_FIFO), "rr" (SCHED_RR)
  std::int64_t priority = 0;        ///< 1..99 for fifo/rr, 0 for other
  std::vector<double> cpus;         ///< CPU affinity (CPU indices); empty: any CPU
  bool lock_memory = false;         ///< mlockall(MCL_CURRENT | MCL_FUTURE) in the process
};
void visit_config(config::Visitor& v, RealtimeSpec& r);

/// One process of the graph.
struct ComponentSpec {
  std::string name;                ///< unique in the graph, e.g. "controller"
  std::string kind;                ///< one of component_kinds(): decides its topics
  std::string binary;              ///< executable name (looked up in the bin directory) or path
  std::string config;              ///< --config file, relative to the repository root; "" = defaults
  std::vector<std::string> args;   ///< extra command-line arguments
  std::string vendor = "fastdds";  ///< "fastdds" or "cyclone": the DDS implementation it uses
  std::vector<std::string> after;  ///< components that must be up before this one starts
  double ready_timeout_s = 15.0;   ///< time to wait for its first component/status, s
  RestartPolicy restart;
  RealtimeSpec realtime;
};
void visit_config(config::Visitor& v, ComponentSpec& c);

/// A delivery delay of one topic in the lockstep runner (components/launch/lockstep): its
/// samples become visible to subscribers this much later than the next tick. The process
/// runner ignores it (DDS on loopback has its own).
struct TopicLatency {
  std::string topic;       ///< a topic some component of the graph publishes, e.g. "vehicle/state"
  double latency_s = 0.0;  ///< s, >= 0
};
void visit_config(config::Visitor& v, TopicLatency& t);

/// A whole graph file.
struct GraphSpec {
  std::string name;         ///< e.g. "sim"
  std::string description;  ///< one line for the user
  std::vector<ComponentSpec> components;
  std::vector<TopicLatency> latencies;  ///< optional: per-topic delivery delays of the lockstep runner
};
void visit_config(config::Visitor& v, GraphSpec& g);

/// What a component kind publishes and subscribes to (topic names of topic_names.hpp), and
/// the DDS vendor it is built on.
struct KindInfo {
  std::string_view kind;
  std::string_view vendor;  ///< "fastdds" or "cyclone"
  std::vector<std::string_view> publishes = {};
  std::vector<std::string_view> subscribes = {};  ///< required: some component must publish each
  std::vector<std::string_view> optional = {};    ///< subscribed, but may come from outside the graph
  bool safety_critical = false;                   ///< must use restart policy "stop_graph"
  /// A kind that publishes no component/status is up when it prints this line on stdout
  /// (antiswing-record prints "ready"); empty: up at its first component/status.
  std::string_view ready_stdout = {};
  /// Subcommand put right after the binary, before --config and --domain (antiswing-record's
  /// "record": its DDS options belong to the subcommand); empty: none.
  std::string_view subcommand = {};
};

/// Every known component kind.
const std::vector<KindInfo>& component_kinds();
/// The kind named `kind`, or nullptr.
const KindInfo* find_kind(std::string_view kind);

/// Parses and schema-checks a graph file. Throws config::ConfigError.
GraphSpec load_graph(const std::string& file);

/// Whether an executable exists for a component's binary (the launcher resolves names
/// against its bin directory; tests substitute a fake).
using BinaryExists = std::function<bool(const ComponentSpec&)>;

/// Checks a loaded graph as a whole; throws config::ConfigError (one line) on the first
/// problem: duplicate or empty names, unknown kind, vendor different from the kind's,
/// a safety-critical component whose policy is not stop_graph, unknown `after` names, a
/// missing binary, a required subscription with no publisher in the graph, a cycle in the
/// start order, real-time settings out of range for the scheduler, a latency on a topic no
/// component of the graph publishes or given twice.
void check_graph(const GraphSpec& g, const std::string& file, const BinaryExists& exists);

/// Component indices in start order: every component after those it names in `after`;
/// ties in file order. Throws config::ConfigError on a cycle (naming it).
std::vector<std::size_t> start_order(const GraphSpec& g, const std::string& file);

/// The plan as text (`antiswing launch --dry-run`): one line per component in start order
/// with binary, config, vendor, policy and real-time settings, then the topic links.
std::string describe_plan(const GraphSpec& g, const std::string& file);

/// Splits the graph's components into those of `b` that differ from `a` (by name, or same
/// name with another binary, config, args, vendor or kind) and those that are the same:
/// what `antiswing swap` restarts and what it keeps running.
struct GraphDiff {
  std::vector<std::string> stop;   ///< in a, not (identically) in b
  std::vector<std::string> start;  ///< in b, not (identically) in a
  std::vector<std::string> keep;   ///< identical in both
};
GraphDiff diff_graphs(const GraphSpec& a, const GraphSpec& b);

}  // namespace antiswing::launch
