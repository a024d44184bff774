// antiswing-launch: runs a graph file as separate processes over DDS (docs/graph.md).
//   antiswing-launch GRAPH [--dry-run] [--duration S] [--scenario FILE] [--arm] [--record DIR | --no-record]
//                          [--run-dir DIR] [--bin-dir DIR] [--root DIR] [--domain N]
//   antiswing-launch restart NAME --run-dir DIR      (ask a running launcher to restart one component)
//   antiswing-launch swap GRAPH --run-dir DIR        (hot swap: replace the components that differ)
//   antiswing-launch report RUN.mcap [--scenario FILE]  (the RMS table of a recorded flight)
// Validates the graph (exit 2 with one line, nothing started), starts the components in
// start order waiting for each one's component/status (read with Cyclone DDS, an observer
// independent of the Fast DDS control path), supervises them per restart policy, and stops
// them in a safe order on SIGINT/SIGTERM, at the end of --duration, or when a stop_graph
// component exits. Exit code 0 if everything ran and stopped as asked, 1 otherwise.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/bus/dds_profiles.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/launch/arm_sequencer.hpp"
#include "antiswing/launch/flight_report.hpp"
#include "antiswing/launch/graph.hpp"
#include "antiswing/launch/run_setup.hpp"
#include "antiswing/launch/supervisor.hpp"
#include "antiswing/recording/mcap.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"

namespace {

namespace fs = std::filesystem;
namespace launch = antiswing::launch;
namespace rt = antiswing::runtime;
using namespace std::chrono_literals;

std::string self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

/// The repository (or install) root: the parent of the config/ directory holding the DDS profiles.
std::string default_root() {
  const fs::path root = antiswing::bus::config_root();
  return root.empty() ? fs::current_path().string() : root.string();
}

std::string control_socket(const std::string& run_dir) { return (fs::path(run_dir) / "control.sock").string(); }

sockaddr_un unix_address(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.size() >= sizeof(a.sun_path)) {
    throw antiswing::config::ConfigError(
        fmt::format("<command line>: key '--run-dir': value '{}': expected a path "
                    "shorter than {} characters for its control socket",
                    path, sizeof(a.sun_path) - 12));
  }
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return a;
}

/// The launcher side of the control socket: a non-blocking Unix datagram socket in the run
/// directory; a request is one datagram ("restart NAME"), the answer one datagram back.
class ControlSocket {
 public:
  explicit ControlSocket(const std::string& path) : path_(path) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    const sockaddr_un a = unix_address(path);
    ::unlink(path.c_str());
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
      throw std::runtime_error(fmt::format("control socket {}: {}", path, std::strerror(errno)));
    }
  }
  ~ControlSocket() {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  ControlSocket(const ControlSocket&) = delete;
  ControlSocket& operator=(const ControlSocket&) = delete;

  /// A request, if one is waiting; `reply` answers it.
  std::optional<std::string> receive() {
    char buf[4096];
    peer_len_ = sizeof(peer_);
    const ssize_t n = ::recvfrom(fd_, buf, sizeof(buf), 0, reinterpret_cast<sockaddr*>(&peer_), &peer_len_);
    if (n <= 0) return std::nullopt;
    return std::string(buf, static_cast<std::size_t>(n));
  }
  void reply(const std::string& text) {
    ::sendto(fd_, text.data(), text.size(), 0, reinterpret_cast<const sockaddr*>(&peer_), peer_len_);
  }

 private:
  std::string path_;
  int fd_ = -1;
  sockaddr_un peer_{};
  socklen_t peer_len_ = 0;
};

/// `antiswing-launch restart|swap ... --run-dir DIR`: sends the request, prints the answer.
int send_request(const std::string& run_dir, const std::string& request, double timeout_s) {
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un self{};
  self.sun_family = AF_UNIX;  // autobind: an abstract address the launcher can answer to
  if (fd < 0 || ::bind(fd, reinterpret_cast<const sockaddr*>(&self), sizeof(sa_family_t)) != 0) {
    std::cerr << "antiswing-launch: cannot open a socket: " << std::strerror(errno) << "\n";
    return rt::kExitFailure;
  }
  const sockaddr_un to = unix_address(control_socket(run_dir));
  if (::sendto(fd, request.data(), request.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to)) < 0) {
    std::cerr << "antiswing-launch: no launcher is running with run directory " << run_dir << " ("
              << std::strerror(errno) << ")\n";
    ::close(fd);
    return rt::kExitFailure;
  }
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout_s);
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  char buf[1024];
  const ssize_t n = ::recv(fd, buf, sizeof(buf), 0);
  ::close(fd);
  if (n <= 0) {
    std::cerr << "antiswing-launch: no answer from the launcher within " << timeout_s << " s\n";
    return rt::kExitFailure;
  }
  const std::string answer(buf, static_cast<std::size_t>(n));
  std::cout << answer << "\n";
  return answer.rfind("ok", 0) == 0 ? rt::kExitOk : rt::kExitFailure;
}

std::string default_run_dir(const std::string& graph_name) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", std::localtime(&now));
  return (fs::path("runs") / fmt::format("{}-{}", graph_name, stamp)).string();
}

std::string text_of(const char* s, std::size_t n) { return {s, strnlen(s, n)}; }

std::vector<std::uint8_t> read_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file + ": cannot open the recording");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Prints the figures of the flight recorded in `file` (nothing but a note if it cannot be read).
void print_report(const std::string& file, const launch::FlightReportOptions& opt, std::ostream& os) {
  try {
    const auto bytes = read_bytes(file);
    const auto contents = antiswing::recording::read_mcap(bytes);
    os << launch::format_report(launch::flight_report(contents, opt), opt);
  } catch (const std::exception& e) {
    os << "antiswing-launch: no flight figures from " << file << ": " << e.what() << "\n";
  }
}

/// `antiswing-launch report RUN.mcap [--scenario FILE]`.
int run_report(const std::string& file, const std::string& scenario) {
  launch::FlightReportOptions opt;
  if (!scenario.empty()) opt = launch::read_scenario(scenario).report;
  const auto bytes = read_bytes(file);
  antiswing::recording::McapContents contents;
  try {
    contents = antiswing::recording::read_mcap(bytes);
  } catch (const antiswing::recording::McapError& e) {
    throw std::runtime_error(file + ": corrupt MCAP file: " + e.what());
  }
  std::cout << launch::format_report(launch::flight_report(contents, opt), opt);
  return rt::kExitOk;
}

const char* mixer_state_name(int s) {
  switch (s) {
    case antiswing_msg_MIXER_DISARMED: return "DISARMED";
    case antiswing_msg_MIXER_ARMED: return "ARMED";
    case antiswing_msg_MIXER_FAILSAFE: return "FAILSAFE";
    case antiswing_msg_MIXER_KILLED: return "KILLED";
    default: return "unknown";
  }
}

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

}  // namespace

int main(int argc, char** argv) {
  std::string graph_file, run_dir, bin_dir, root, restart_name, swap_graph, report_file, scenario_file, record_dir;
  double duration = 0.0, arm_timeout = 60.0;
  int domain = 0;
  bool dry_run = false, arm = false, no_record = false;
  std::string log_level = "info";
  CLI::App app{"antiswing-launch: runs a graph file (deploy/graphs/*.yaml) as processes over DDS"};
  app.add_option("graph", graph_file, "graph file, e.g. deploy/graphs/sim.yaml");
  app.add_flag("--dry-run", dry_run, "check the graph, print the plan, start nothing");
  auto* duration_opt =
      app.add_option("--duration", duration,
                     "stop the graph after this many seconds, from arming with --arm (0: until SIGINT/SIGTERM; "
                     "default with --scenario or --arm: the scenario's duration)")
          ->check(CLI::Range(0.0, 1e7));
  app.add_option("--scenario", scenario_file, "scenario file flown by the graph's simulator (overrides its config's)");
  app.add_flag("--arm", arm, "arm the mixer (command/arming ARM) once the safety monitor reports NOMINAL");
  app.add_option("--arm-timeout", arm_timeout, "give up arming after this many seconds (exit 1)")
      ->check(CLI::Range(1.0, 600.0));
  app.add_option("--record", record_dir,
                 "record every topic to DIR/<run>.mcap with antiswing-record (default: on, DIR = the run directory)");
  app.add_flag("--no-record", no_record, "do not record the run");
  app.add_option("--run-dir", run_dir, "logs and the control socket go here (default runs/<graph>-<time>)");
  app.add_option("--bin-dir", bin_dir, "where the components' binaries are (default: beside antiswing-launch)");
  app.add_option("--root", root,
                 "the components' working directory; graph configs are relative to it "
                 "(default: the repository root)");
  app.add_option("--domain", domain, "DDS domain id of the graph")->check(CLI::Range(0, 232));
  app.add_option("--log-level", log_level, "log level");
  auto* restart = app.add_subcommand("restart", "ask the launcher running with --run-dir to restart one component");
  restart->add_option("name", restart_name, "component name")->required();
  restart->add_option("--run-dir", run_dir, "the running launcher's run directory")->required();
  auto* swap = app.add_subcommand(
      "swap", "ask the launcher running with --run-dir to swap to another graph (disarmed only; docs/graph.md)");
  swap->add_option("graph", swap_graph, "the graph to swap to, e.g. deploy/graphs/hil.yaml")->required();
  swap->add_option("--run-dir", run_dir, "the running launcher's run directory")->required();
  auto* report = app.add_subcommand("report", "print the RMS table and checks of a recorded flight");
  report->add_option("file", report_file, "MCAP recording of a launched flight")->required();
  report->add_option("--scenario", scenario_file, "the scenario it flew (set-point and push; default: hover at 1 m)");

  return rt::run_main("launch", app, argc, argv, [&]() -> int {
    if (*restart) return send_request(run_dir, "restart " + restart_name, 60.0);
    if (*swap) return send_request(run_dir, "swap " + fs::absolute(swap_graph).string(), 180.0);
    if (*report) return run_report(report_file, scenario_file);
    if (graph_file.empty()) {
      throw antiswing::config::ConfigError("<command line>: key 'graph': value '': expected a graph file");
    }
    if (no_record && !record_dir.empty()) {
      throw antiswing::config::ConfigError(
          "<command line>: key '--no-record': value 'true': expected either --record DIR or --no-record");
    }
    if (root.empty()) root = default_root();
    if (bin_dir.empty()) bin_dir = self_dir();
    const auto exists = [&](const launch::ComponentSpec& c) {
      return ::access(launch::resolve_binary(c, bin_dir).c_str(), X_OK) == 0;
    };
    const launch::GraphSpec file_graph = launch::load_graph(graph_file);
    launch::check_graph(file_graph, graph_file, exists);
    if (run_dir.empty()) run_dir = default_run_dir(file_graph.name);
    launch::RunSetup setup{.root = root, .run_dir = run_dir, .scenario_file = dry_run ? "" : scenario_file};
    if (!no_record) {
      setup.recording =
          (fs::path(record_dir.empty() ? run_dir : record_dir) / (fs::path(run_dir).filename().string() + ".mcap"))
              .string();
    }
    const launch::GraphSpec g = launch::prepare_graph(file_graph, setup);
    if (!no_record) {
      const launch::ComponentSpec& rec = g.components.front();
      if (!exists(rec)) {
        throw antiswing::config::ConfigError(
            fmt::format("<command line>: key '--record': value '{}': expected {} (or --no-record)", setup.recording,
                        launch::resolve_binary(rec, bin_dir)));
      }
    }
    const auto order = launch::start_order(g, graph_file);
    const launch::ScenarioFacts scenario =
        !scenario_file.empty() ? launch::read_scenario(scenario_file) : launch::graph_scenario(g, root);
    if (duration_opt->count() == 0 && (!scenario_file.empty() || arm) && !scenario.file.empty()) {
      duration = scenario.duration_s;
    }
    if (dry_run) {
      std::cout << launch::describe_plan(g, graph_file);
      std::cout << fmt::format("bin dir {}; root {}; domain {}\n", bin_dir, root, domain);
      if (!scenario.file.empty()) {
        std::cout << fmt::format("scenario {} ({}, {} s){}\n", scenario.name, scenario.file, scenario.duration_s,
                                 scenario_file.empty() ? "" : ": overrides the simulator's");
      }
      std::cout << fmt::format("arm: {}; duration: {}; recording: {}\n", arm ? "once safety is NOMINAL" : "no",
                               duration > 0.0 ? fmt::format("{} s{}", duration, arm ? " from arming" : "")
                                              : std::string("until SIGINT/SIGTERM"),
                               no_record ? "off" : setup.recording);
      return rt::kExitOk;
    }
    fs::create_directories(run_dir);
    if (!setup.recording.empty()) fs::create_directories(fs::path(setup.recording).parent_path());
    launch::SupervisorOptions opt{.root = root, .bin_dir = bin_dir, .run_dir = run_dir, .domain = domain};

    antiswing::bus::CycloneParticipant dp(domain);
    auto status = dp.subscriber(antiswing::bus::cyclone_topics::kComponentStatus);
    auto safety = dp.subscriber(antiswing::bus::cyclone_topics::kSafetyStatus);
    auto mixer = dp.subscriber(antiswing::bus::cyclone_topics::kMixerStatus);
    std::optional<antiswing::bus::Publisher<antiswing_msg_ArmingCommand>> arming;
    if (arm) arming.emplace(dp.publisher(antiswing::bus::cyclone_topics::kArming));
    launch::Supervisor sup(g, order, opt, std::cout);
    launch::ArmSequencer arm_seq(1.0, arm_timeout);
    int mixer_state = -1, safety_state = -1;
    status.on_sample([&](const antiswing_msg_ComponentStatus& s) {
      if (s.health == antiswing_msg_HEALTH_STOPPING) return;
      sup.mark_ready(text_of(s.name, sizeof(s.name)), static_cast<std::int64_t>(s.timestamp));
    });
    safety.on_sample([&](const antiswing_msg_SafetyStatus& s) {
      safety_state = s.state;
      arm_seq.on_safety(s.state, text_of(s.reason, sizeof(s.reason)));
    });
    mixer.on_sample([&](const antiswing_msg_MixerStatus& s) {
      mixer_state = s.state;
      arm_seq.on_mixer(s.state, text_of(s.reason, sizeof(s.reason)));
    });
    const auto pump = [&](std::chrono::milliseconds wait) {
      status.poll();
      safety.poll();
      mixer.poll();
      std::this_thread::sleep_for(wait);
    };
    ControlSocket control(control_socket(run_dir));
    std::cout << fmt::format("antiswing-launch: graph '{}' from {}; logs in {}/logs{}\n", g.name, graph_file, run_dir,
                             setup.recording.empty() ? "" : "; recording to " + setup.recording)
              << std::flush;
    if (!scenario_file.empty()) {
      std::cout << fmt::format("antiswing-launch: scenario '{}' from {} ({} s)\n", scenario.name, scenario_file,
                               scenario.duration_s);
    }
    if (!sup.start_all(pump)) {
      std::cout << "antiswing-launch: the graph did not come up: " << sup.why_stopped() << "\n";
      return rt::kExitFailure;
    }
    std::cout << "antiswing-launch: all components are up\n" << std::flush;
    auto t0 = std::chrono::steady_clock::now();
    const auto t_start = t0;
    std::string why = "SIGINT/SIGTERM";
    bool arm_failed = false, flying = !arm;
    std::uint32_t command_id = 0;
    bool swapped = false;
    auto swapped_at = t_start;
    for (;;) {
      pump(20ms);
      const auto now = std::chrono::steady_clock::now();
      if (!sup.tick(now)) {
        why = sup.why_stopped();
        break;
      }
      if (rt::shutdown_requested()) break;
      if (arm && !flying) {
        const double t = std::chrono::duration<double>(now - t_start).count();
        if (arm_seq.step(t)) {
          antiswing_msg_ArmingCommand cmd{};
          cmd.timestamp_sample = cmd.timestamp = now_ns();
          cmd.command_id = ++command_id;
          cmd.kind = antiswing_msg_ARM_ARM;
          std::snprintf(cmd.source, sizeof(cmd.source), "antiswing launch --arm");
          arming->wait_for_readers(1, 2s);
          arming->publish(cmd);
          std::cout << fmt::format("antiswing-launch: safety NOMINAL, mixer DISARMED: ARM sent (command {})\n",
                                   command_id)
                    << std::flush;
        }
        if (arm_seq.phase() == launch::ArmSequencer::Phase::kArmed) {
          flying = true;
          t0 = now;
          std::cout << fmt::format("antiswing-launch: armed{}\n",
                                   duration > 0.0 ? fmt::format("; flying for {} s", duration) : std::string())
                    << std::flush;
        } else if (arm_seq.phase() == launch::ArmSequencer::Phase::kFailed) {
          why = "arming failed: " + arm_seq.why();
          arm_failed = true;
          break;
        }
      }
      if (swapped && safety_state == antiswing_msg_SAFETY_NOMINAL) {
        std::cout << fmt::format("antiswing-launch: safety NOMINAL {:.2f} s after the swap: arming allowed\n",
                                 std::chrono::duration<double>(now - swapped_at).count())
                  << std::flush;
        swapped = false;
      }
      if (flying && duration > 0.0 && now - t0 >= std::chrono::duration<double>(duration)) {
        why = fmt::format("--duration {} s reached", duration);
        break;
      }
      if (auto req = control.receive()) {
        if (req->rfind("restart ", 0) == 0) {
          const std::string name = req->substr(8);
          const bool ok = sup.restart(name, pump);
          control.reply(ok ? "ok: " + name + " restarted and up" : "error: " + name + ": " + sup.why_stopped());
        } else if (req->rfind("swap ", 0) == 0) {
          const std::string file = req->substr(5);
          if (mixer_state == antiswing_msg_MIXER_ARMED || mixer_state == antiswing_msg_MIXER_FAILSAFE) {
            control.reply(fmt::format("error: swap refused: the mixer is {}; disarm first (antiswing disarm)",
                                      mixer_state_name(mixer_state)));
            std::cout << "antiswing-launch: swap to " << file << " refused: the mixer is "
                      << mixer_state_name(mixer_state) << "\n"
                      << std::flush;
            continue;
          }
          if (arm && !flying) {
            control.reply("error: swap refused: the launcher is arming the mixer (--arm)");
            continue;
          }
          try {
            const launch::GraphSpec next_file = launch::load_graph(file);
            launch::check_graph(next_file, file, exists);
            const launch::GraphSpec next = launch::prepare_graph(next_file, setup);
            auto next_order = launch::start_order(next, file);
            launch::GraphDiff diff;
            const bool ok = sup.swap(next, std::move(next_order), pump, &diff);
            swapped = true;
            swapped_at = std::chrono::steady_clock::now();
            control.reply(ok ? fmt::format("ok: swapped to '{}': stopped [{}], started [{}], kept [{}]; arming is "
                                           "allowed again once safety is NOMINAL",
                                           next.name, fmt::join(diff.stop, ", "), fmt::join(diff.start, ", "),
                                           fmt::join(diff.keep, ", "))
                             : "error: swap to '" + next.name + "' failed: " + sup.why_stopped());
          } catch (const antiswing::config::ConfigError& e) {
            control.reply(std::string("error: swap refused: ") + e.what());
          }
        } else {
          control.reply("error: unknown request '" + *req + "'");
        }
      }
    }
    std::cout << "antiswing-launch: stopping the graph (" << why << ")\n" << std::flush;
    sup.stop_all();
    std::cout << fmt::format("antiswing-launch: stopped; logs in {}/logs\n", run_dir) << std::flush;
    if (!setup.recording.empty()) {
      std::error_code ec;
      const auto size = fs::file_size(setup.recording, ec);
      std::cout << fmt::format("antiswing-launch: recording {} ({:.1f} MB): antiswing info {} | antiswing plot {}\n",
                               setup.recording, ec ? 0.0 : static_cast<double>(size) / 1e6, setup.recording,
                               setup.recording);
      if (!ec && !scenario.file.empty()) print_report(setup.recording, scenario.report, std::cout);
      std::cout << std::flush;
    }
    return sup.clean() && !arm_failed ? rt::kExitOk : rt::kExitFailure;
  });
}
