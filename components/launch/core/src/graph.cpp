#include "antiswing/launch/graph.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "antiswing/config/yaml_loader.hpp"

namespace antiswing::launch {
namespace {

using config::ConfigError;

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& value,
                       const std::string& expected) {
  throw ConfigError(fmt::format("{}: key '{}': value '{}': expected {}", file, key, value, expected));
}

std::string component_key(std::size_t i, std::string_view field) { return fmt::format("components[{}].{}", i, field); }

bool same_process(const ComponentSpec& a, const ComponentSpec& b) {
  return a.kind == b.kind && a.binary == b.binary && a.config == b.config && a.args == b.args && a.vendor == b.vendor;
}

}  // namespace

void visit_config(config::Visitor& v, RestartPolicy& r) {
  using config::field;
  v.choice("policy", r.policy, {"respawn", "stop_graph", "ignore"},
           "when the process exits on its own: respawn it, stop the whole graph, or leave it stopped");
  field(v, "max_restarts", r.max_restarts, {.unit = "1", .min = 0, .max = 100, .description = "respawns allowed"});
  field(v, "backoff_s", r.backoff_s,
        {.unit = "s", .min = 0.0, .max = 60.0, .description = "delay before the first respawn; doubles each time"});
  field(v, "backoff_max_s", r.backoff_max_s,
        {.unit = "s", .min = 0.0, .max = 600.0, .description = "upper limit of the respawn delay"});
}

void visit_config(config::Visitor& v, RealtimeSpec& r) {
  using config::field;
  v.choice("scheduler", r.scheduler, {"other", "fifo", "rr"}, "scheduling policy: SCHED_OTHER, SCHED_FIFO, SCHED_RR");
  field(v, "priority", r.priority,
        {.unit = "1", .min = 0, .max = 99, .description = "real-time priority (1..99 for fifo/rr, 0 for other)"});
  field(v, "cpus", r.cpus, {.unit = "1", .min = 0, .max = 1023, .description = "CPU affinity; empty: any CPU"});
  field(v, "lock_memory", r.lock_memory, "mlockall(MCL_CURRENT | MCL_FUTURE) in the process");
}

void visit_config(config::Visitor& v, ComponentSpec& c) {
  using config::field;
  field(v, "name", c.name, "unique name of the component in the graph");
  field(v, "kind", c.kind,
        "component kind (decides its topics): simulator, mocap_bridge, swing_sensor, imu, "
        "estimator, controller, mixer, safety_monitor, heartbeat, recorder");
  field(v, "binary", c.binary, "executable: a name in the launcher's bin directory, or a path");
  field(v, "config", c.config, "--config file, relative to the repository root; empty: the process's defaults");
  field(v, "args", c.args, "extra command-line arguments");
  v.choice("vendor", c.vendor, {"fastdds", "cyclone"}, "DDS implementation the process is built on");
  field(v, "after", c.after, "components that must be up (first component/status) before this one starts");
  field(v, "ready_timeout_s", c.ready_timeout_s,
        {.unit = "s", .min = 0.1, .max = 300.0, .description = "time to wait for the first component/status"});
  field(v, "restart", c.restart, "restart policy");
  field(v, "realtime", c.realtime, "real-time settings to request (applied where permitted, reported where not)");
}

void visit_config(config::Visitor& v, TopicLatency& t) {
  using config::field;
  field(v, "topic", t.topic, "topic name (one a component of the graph publishes)");
  field(v, "latency_s", t.latency_s,
        {.unit = "s", .min = 0.0, .max = 1.0, .description = "extra delivery delay in the lockstep runner"});
}

void visit_config(config::Visitor& v, GraphSpec& g) {
  config::field(v, "name", g.name, "graph name");
  config::field(v, "description", g.description, "one line for the user");
  config::list(v, "components", g.components, "the processes of the graph");
  config::list(v, "latencies", g.latencies,
               "optional: per-topic delivery delays of the lockstep runner (eval, tune); ignored by the launcher");
}

const std::vector<KindInfo>& component_kinds() {
  static const std::vector<KindInfo> kKinds{
      {.kind = "simulator",
       .vendor = "fastdds",
       .publishes = {"sensors/imu", "payload/swing_raw", "sim/ground_truth", "component/status"},
       .subscribes = {"actuators/motors"},
       .optional = {"sim/command"}},
      {.kind = "mocap_bridge", .vendor = "fastdds", .publishes = {"mocap/pose", "component/status"}},
      {.kind = "swing_sensor",
       .vendor = "fastdds",
       .publishes = {"payload/swing", "component/status"},
       .optional = {"payload/swing_raw", "vehicle/state"}},
      {.kind = "imu", .vendor = "fastdds", .publishes = {"sensors/imu", "component/status"}},
      {.kind = "estimator",
       .vendor = "fastdds",
       .publishes = {"vehicle/state", "component/status"},
       .subscribes = {"mocap/pose", "sensors/imu", "payload/swing"}},
      {.kind = "controller",
       .vendor = "fastdds",
       .publishes = {"control/wrench", "control/status", "component/status"},
       .subscribes = {"vehicle/state", "safety/status"},
       .optional = {"setpoint", "actuators/allocation", "actuators/status"}},
      {.kind = "mixer",
       .vendor = "fastdds",
       .publishes = {"actuators/motors", "actuators/allocation", "actuators/status", "component/status"},
       .subscribes = {"control/wrench", "safety/status"},
       .optional = {"command/arming"},
       .safety_critical = true},
      {.kind = "safety_monitor",
       .vendor = "cyclone",
       .publishes = {"safety/status", "component/status"},
       .subscribes = {"vehicle/state", "control/wrench", "actuators/motors", "component/status"},
       .optional = {"mocap/pose", "sensors/imu", "payload/swing", "setpoint", "actuators/allocation",
                    "actuators/status"},
       .safety_critical = true},
      // antiswing-heartbeat: a liveness probe, and the stand-in of the launcher's own tests.
      {.kind = "heartbeat", .vendor = "fastdds", .publishes = {"component/status"}},
      // antiswing-record record: the MCAP recorder (`antiswing launch --record`, docs/recording.md); a
      // Cyclone observer of every topic, none of them required.
      {.kind = "recorder", .vendor = "cyclone", .ready_stdout = "ready", .subcommand = "record"},
  };
  return kKinds;
}

const KindInfo* find_kind(std::string_view kind) {
  for (const auto& k : component_kinds()) {
    if (k.kind == kind) return &k;
  }
  return nullptr;
}

GraphSpec load_graph(const std::string& file) { return config::load_file<GraphSpec>(file); }

void check_graph(const GraphSpec& g, const std::string& file, const BinaryExists& exists) {
  if (g.components.empty()) fail(file, "components", "<empty>", "at least one component");
  std::map<std::string, std::size_t> by_name;
  std::vector<std::string> kind_names;
  for (const auto& k : component_kinds()) kind_names.emplace_back(k.kind);
  for (std::size_t i = 0; i < g.components.size(); ++i) {
    const ComponentSpec& c = g.components[i];
    if (c.name.empty()) fail(file, component_key(i, "name"), "", "a non-empty name");
    if (!by_name.emplace(c.name, i).second) {
      fail(file, component_key(i, "name"), c.name,
           "a name used once (also components[" + std::to_string(by_name[c.name]) + "])");
    }
    const KindInfo* k = find_kind(c.kind);
    if (k == nullptr) {
      fail(file, component_key(i, "kind"), c.kind, fmt::format("one of {{{}}}", fmt::join(kind_names, ", ")));
    }
    if (c.vendor != k->vendor) {
      fail(file, component_key(i, "vendor"), c.vendor,
           fmt::format("'{}' (a {} is built on {})", k->vendor, c.kind, k->vendor));
    }
    if (k->safety_critical && c.restart.policy != "stop_graph") {
      fail(file, component_key(i, "restart.policy"), c.restart.policy,
           fmt::format("'stop_graph' (the {} is safety-critical: its death stops the graph)", c.kind));
    }
    if (c.binary.empty()) fail(file, component_key(i, "binary"), "", "an executable name or path");
    const bool rt = c.realtime.scheduler != "other";
    if (rt && c.realtime.priority < 1) {
      fail(file, component_key(i, "realtime.priority"), std::to_string(c.realtime.priority),
           "1..99 with scheduler " + c.realtime.scheduler);
    }
    if (!rt && c.realtime.priority != 0) {
      fail(file, component_key(i, "realtime.priority"), std::to_string(c.realtime.priority), "0 with scheduler other");
    }
    for (std::size_t j = 0; j < c.realtime.cpus.size(); ++j) {
      const double cpu = c.realtime.cpus[j];
      if (cpu != static_cast<double>(static_cast<int>(cpu))) {
        fail(file, fmt::format("components[{}].realtime.cpus[{}]", i, j), fmt::format("{}", cpu), "a CPU index");
      }
    }
  }
  for (std::size_t i = 0; i < g.components.size(); ++i) {
    const ComponentSpec& c = g.components[i];
    for (std::size_t j = 0; j < c.after.size(); ++j) {
      if (!by_name.contains(c.after[j])) {
        fail(file, fmt::format("components[{}].after[{}]", i, j), c.after[j], "the name of a component of the graph");
      }
    }
  }
  // Every required subscription has a publisher in the graph.
  std::set<std::string_view> published;
  for (const auto& c : g.components) {
    for (auto t : find_kind(c.kind)->publishes) published.insert(t);
  }
  for (std::size_t i = 0; i < g.components.size(); ++i) {
    const ComponentSpec& c = g.components[i];
    for (auto t : find_kind(c.kind)->subscribes) {
      if (!published.contains(t)) {
        fail(file, component_key(i, "kind"), c.kind,
             fmt::format("a publisher of '{}' in the graph (the {} subscribes to it; no component publishes it)", t,
                         c.name));
      }
    }
  }
  // Latencies only on topics of the graph, each once.
  std::set<std::string> with_latency;
  for (std::size_t i = 0; i < g.latencies.size(); ++i) {
    const TopicLatency& l = g.latencies[i];
    if (!published.contains(l.topic)) {
      fail(file, fmt::format("latencies[{}].topic", i), l.topic, "a topic a component of the graph publishes");
    }
    if (!with_latency.insert(l.topic).second) {
      fail(file, fmt::format("latencies[{}].topic", i), l.topic, "each topic once in latencies");
    }
  }
  (void)start_order(g, file);  // cycles
  for (std::size_t i = 0; i < g.components.size(); ++i) {
    if (exists && !exists(g.components[i])) {
      fail(file, component_key(i, "binary"), g.components[i].binary, "an existing executable");
    }
  }
}

std::vector<std::size_t> start_order(const GraphSpec& g, const std::string& file) {
  const std::size_t n = g.components.size();
  std::map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < n; ++i) by_name.emplace(g.components[i].name, i);
  // Depth-first topological sort in file order; state 0 new, 1 on the stack, 2 done.
  std::vector<int> state(n, 0);
  std::vector<std::size_t> order;
  std::vector<std::size_t> stack;
  std::function<void(std::size_t)> visit = [&](std::size_t i) {
    if (state[i] == 2) return;
    if (state[i] == 1) {
      std::string cycle;
      const auto from = std::find(stack.begin(), stack.end(), i);
      for (auto it = from; it != stack.end(); ++it) cycle += g.components[*it].name + " -> ";
      cycle += g.components[i].name;
      fail(file, component_key(i, "after"), cycle, "no cycle in the start order");
    }
    state[i] = 1;
    stack.push_back(i);
    for (const auto& dep : g.components[i].after) {
      const auto it = by_name.find(dep);
      if (it != by_name.end()) visit(it->second);
    }
    stack.pop_back();
    state[i] = 2;
    order.push_back(i);
  };
  for (std::size_t i = 0; i < n; ++i) visit(i);
  return order;
}

std::string describe_plan(const GraphSpec& g, const std::string& file) {
  std::ostringstream os;
  os << fmt::format("graph '{}' ({}): {}\n", g.name, file, g.description);
  int step = 1;
  for (std::size_t i : start_order(g, file)) {
    const ComponentSpec& c = g.components[i];
    std::string rt =
        c.realtime.scheduler == "other" ? "other" : fmt::format("{} {}", c.realtime.scheduler, c.realtime.priority);
    if (!c.realtime.cpus.empty()) rt += fmt::format(" cpus [{}]", fmt::join(c.realtime.cpus, ","));
    if (c.realtime.lock_memory) rt += " mlockall";
    std::string restart = c.restart.policy == "respawn" ? fmt::format("respawn (max {}, backoff {} s)",
                                                                      c.restart.max_restarts, c.restart.backoff_s)
                                                        : c.restart.policy;
    os << fmt::format("{:2}. {:<15} {} --config {}{}{}  [{}; {}; {}]\n", step++, c.name, c.binary,
                      c.config.empty() ? "<defaults>" : c.config, c.args.empty() ? "" : " ", fmt::join(c.args, " "),
                      c.vendor, restart, rt);
  }
  os << "topics:\n";
  std::map<std::string_view, std::vector<std::string>> pubs, subs;
  for (const auto& c : g.components) {
    const KindInfo* k = find_kind(c.kind);
    if (k == nullptr) continue;
    for (auto t : k->publishes) pubs[t].push_back(c.name);
    for (auto t : k->subscribes) subs[t].push_back(c.name);
    for (auto t : k->optional) subs[t].push_back(c.name + "?");
  }
  std::set<std::string_view> all;
  for (const auto& [t, _] : pubs) all.insert(t);
  for (const auto& [t, _] : subs) all.insert(t);
  for (auto t : all) {
    const auto p = pubs.find(t);
    const auto s = subs.find(t);
    os << fmt::format("  {:<22} {} -> {}\n", t,
                      p == pubs.end() ? "(outside the graph)" : fmt::format("{}", fmt::join(p->second, ", ")),
                      s == subs.end() ? "(no subscriber)" : fmt::format("{}", fmt::join(s->second, ", ")));
  }
  return os.str();
}

GraphDiff diff_graphs(const GraphSpec& a, const GraphSpec& b) {
  GraphDiff d;
  for (const auto& ca : a.components) {
    const auto it = std::find_if(b.components.begin(), b.components.end(),
                                 [&](const ComponentSpec& cb) { return cb.name == ca.name; });
    if (it != b.components.end() && same_process(ca, *it)) {
      d.keep.push_back(ca.name);
    } else {
      d.stop.push_back(ca.name);
    }
  }
  for (const auto& cb : b.components) {
    if (std::find(d.keep.begin(), d.keep.end(), cb.name) == d.keep.end()) d.start.push_back(cb.name);
  }
  return d;
}

}  // namespace antiswing::launch
