#pragma once
/// The launcher's process supervisor (antiswing-launch, docs/graph.md): starts the
/// components of a checked graph in start order, waits until each is up, collects their
/// output (prefixed on the launcher's stdout, raw in <run_dir>/logs/<name>.log), applies each
/// component's restart policy when it exits, and stops the graph in a safe order (mixers
/// first, so the rotors stop before anything they depend on, then the rest in reverse start
/// order).
///
/// Time and readiness come from outside: `tick(now)` is called by the launcher's loop with the
/// monotonic time, and `mark_ready(status_name)` when a component/status heartbeat of that
/// name arrives (main wires a Cyclone DDS reader). No DDS here.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "antiswing/launch/graph.hpp"

namespace antiswing::launch {

/// Where and how the processes run.
struct SupervisorOptions {
  std::string root;     ///< repository (or install) root: the children's working directory; configs relative to it
  std::string bin_dir;  ///< where binary names are looked up
  std::string run_dir;  ///< logs go to <run_dir>/logs
  int domain = 0;       ///< --domain passed to every component
  double stop_grace_s = 5.0;  ///< SIGTERM, then SIGKILL after this long, s
};

/// The full path of a component's binary: as is if it contains '/', else in bin_dir.
std::string resolve_binary(const ComponentSpec& c, const std::string& bin_dir);

/// The argument vector a component is started with: binary, its kind's subcommand (if any),
/// --config <root>/<config> (if any), --domain N, then its args.
std::vector<std::string> command_line(const ComponentSpec& c, const SupervisorOptions& opt);

class Supervisor {
 public:
  using Clock = std::chrono::steady_clock;

  /// One child: its state as the supervisor sees it.
  enum class State { kPending, kStarting, kUp, kBackoff, kStopped, kFailed };
  struct Child {
    const ComponentSpec* spec = nullptr;
    State state = State::kPending;
    pid_t pid = -1;
    int out_fd = -1, err_fd = -1;
    std::string out_buf, err_buf;  ///< partial lines
    int log_fd = -1;
    std::int64_t restarts = 0;
    Clock::time_point started{}, backoff_until{};
    std::optional<int> last_exit;  ///< exit code, 128 + signal when killed
    bool ready = false;
  };

  /// `g` must have passed check_graph() (the supervisor keeps a copy). `out` gets the prefixed
  /// output and the launcher's own lines.
  Supervisor(const GraphSpec& g, std::vector<std::size_t> order, SupervisorOptions opt, std::ostream& out);
  ~Supervisor();  ///< stops whatever still runs
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Starts every component in start order, each after the previous ones are up (first
  /// component/status). `pump(wait)` is called while waiting (reads DDS, calls mark_ready).
  /// False (and the graph stopped) if one did not come up in its ready_timeout_s or exited.
  bool start_all(const std::function<void(std::chrono::milliseconds)>& pump);

  /// A component/status heartbeat named `status_name`, published at `timestamp_ns`
  /// (CLOCK_MONOTONIC, the steady clock here), arrived. Heartbeats older than the
  /// component's current start (e.g. the last one of the instance before a restart) are
  /// ignored.
  void mark_ready(const std::string& status_name, std::int64_t timestamp_ns);

  /// Collects output, reaps exited children, applies restart policies. Returns false once the
  /// graph must stop (a stop_graph component exited, or a respawn limit was reached).
  bool tick(Clock::time_point now);

  /// Stops one component (SIGTERM, SIGKILL after the grace) and starts it again, waiting for
  /// it to come up. False if it is unknown or did not come up.
  bool restart(const std::string& name, const std::function<void(std::chrono::milliseconds)>& pump);

  /// Hot swap (`antiswing swap GRAPH`): replaces the running graph by `next` (checked, with
  /// its start order `next_order`). Stops the components that differ (diff_graphs: mixers
  /// first, then reverse start order), keeps the identical ones running, and starts the new
  /// ones in start order, each after the previous is up. False (why_stopped() says why) if
  /// one did not come up; what is up stays up. `diff` gets what was stopped, started, kept.
  bool swap(const GraphSpec& next, std::vector<std::size_t> next_order,
            const std::function<void(std::chrono::milliseconds)>& pump, GraphDiff* diff = nullptr);

  /// Stops every component in the safe order. Idempotent.
  void stop_all();

  /// The graph now running (the last swapped-in one).
  [[nodiscard]] const GraphSpec& graph() const { return *g_; }
  /// The pid of a running component, -1 if it is not running or unknown.
  [[nodiscard]] pid_t pid_of(const std::string& name) const;

  /// True if every exit so far was one the supervisor asked for and nothing failed to start.
  [[nodiscard]] bool clean() const { return clean_; }
  [[nodiscard]] const std::vector<Child>& children() const { return children_; }
  [[nodiscard]] std::string why_stopped() const { return why_; }

 private:
  Child* find(const std::string& name);
  bool spawn(Child& c);
  void stop(Child& c);
  void drain(Child& c, bool all);
  void emit(Child& c, std::string& buf, const char* data, std::size_t n, bool flush);
  bool reap(Child& c, bool block, std::chrono::milliseconds wait);
  bool wait_up(Child& c, const std::function<void(std::chrono::milliseconds)>& pump);
  void set_ready(Child& c);
  /// Child indices in the safe stop order: mixers first, then reverse start order.
  std::vector<std::size_t> safe_stop_order() const;

  std::list<GraphSpec> graphs_;  // every graph run so far (children point into the last)
  const GraphSpec* g_ = nullptr;
  std::vector<std::size_t> order_;
  SupervisorOptions opt_;
  std::ostream& out_;
  std::vector<Child> children_;  // in graph-file order
  bool clean_ = true;
  bool stopping_ = false;
  std::string why_;
};

}  // namespace antiswing::launch
