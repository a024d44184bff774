// antiswing-launch: runs a graph file as separate processes over DDS (docs/graph.md).
//   antiswing-launch GRAPH [--dry-run] [--duration S] [--run-dir DIR] [--bin-dir DIR] [--root DIR] [--domain N]
//   antiswing-launch restart NAME --run-dir DIR      (ask a running launcher to restart one component)
// Validates the graph (exit 2 with one line, nothing started), starts the components in
// start order waiting for each one's component/status (read with Cyclone DDS, an observer
// independent of the Fast DDS control path), supervises them per restart policy, and stops
// them in a safe order on SIGINT/SIGTERM, at the end of --duration, or when a stop_graph
// component exits. Exit code 0 if everything ran and stopped as asked, 1 otherwise.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/bus/dds_profiles.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/launch/graph.hpp"
#include "antiswing/launch/supervisor.hpp"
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
    char buf[512];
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

/// `antiswing-launch restart NAME --run-dir DIR`: sends the request, prints the answer.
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
  char buf[512];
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

}  // namespace

int main(int argc, char** argv) {
  std::string graph_file, run_dir, bin_dir, root, restart_name;
  double duration = 0.0;
  int domain = 0;
  bool dry_run = false;
  std::string log_level = "info";
  CLI::App app{"antiswing-launch: runs a graph file (deploy/graphs/*.yaml) as processes over DDS"};
  app.add_option("graph", graph_file, "graph file, e.g. deploy/graphs/sim.yaml");
  app.add_flag("--dry-run", dry_run, "check the graph, print the plan, start nothing");
  app.add_option("--duration", duration, "stop the graph after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e7));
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

  return rt::run_main("launch", app, argc, argv, [&]() -> int {
    if (*restart) return send_request(run_dir, "restart " + restart_name, 60.0);
    if (graph_file.empty()) {
      throw antiswing::config::ConfigError("<command line>: key 'graph': value '': expected a graph file");
    }
    if (root.empty()) root = default_root();
    if (bin_dir.empty()) bin_dir = self_dir();
    const launch::GraphSpec g = launch::load_graph(graph_file);
    launch::check_graph(g, graph_file, [&](const launch::ComponentSpec& c) {
      return ::access(launch::resolve_binary(c, bin_dir).c_str(), X_OK) == 0;
    });
    const auto order = launch::start_order(g, graph_file);
    if (dry_run) {
      std::cout << launch::describe_plan(g, graph_file);
      std::cout << fmt::format("bin dir {}; root {}; domain {}\n", bin_dir, root, domain);
      return rt::kExitOk;
    }
    if (run_dir.empty()) run_dir = default_run_dir(g.name);
    fs::create_directories(run_dir);
    launch::SupervisorOptions opt{.root = root, .bin_dir = bin_dir, .run_dir = run_dir, .domain = domain};

    antiswing::bus::CycloneParticipant dp(domain);
    auto status = dp.subscriber(antiswing::bus::cyclone_topics::kComponentStatus);
    launch::Supervisor sup(g, order, opt, std::cout);
    status.on_sample([&](const antiswing_msg_ComponentStatus& s) {
      if (s.health == antiswing_msg_HEALTH_STOPPING) return;
      sup.mark_ready(std::string(s.name, strnlen(s.name, sizeof(s.name))), static_cast<std::int64_t>(s.timestamp));
    });
    const auto pump = [&](std::chrono::milliseconds wait) {
      status.poll();
      std::this_thread::sleep_for(wait);
    };
    ControlSocket control(control_socket(run_dir));
    std::cout << fmt::format("antiswing-launch: graph '{}' from {}; logs in {}/logs\n", g.name, graph_file, run_dir)
              << std::flush;
    if (!sup.start_all(pump)) {
      std::cout << "antiswing-launch: the graph did not come up: " << sup.why_stopped() << "\n";
      return rt::kExitFailure;
    }
    std::cout << "antiswing-launch: all components are up\n" << std::flush;
    const auto t0 = std::chrono::steady_clock::now();
    std::string why = "SIGINT/SIGTERM";
    for (;;) {
      pump(20ms);
      const auto now = std::chrono::steady_clock::now();
      if (!sup.tick(now)) {
        why = sup.why_stopped();
        break;
      }
      if (rt::shutdown_requested()) break;
      if (duration > 0.0 && now - t0 >= std::chrono::duration<double>(duration)) {
        why = fmt::format("--duration {} s reached", duration);
        break;
      }
      if (auto req = control.receive()) {
        if (req->rfind("restart ", 0) == 0) {
          const std::string name = req->substr(8);
          const bool ok = sup.restart(name, pump);
          control.reply(ok ? "ok: " + name + " restarted and up" : "error: " + name + ": " + sup.why_stopped());
        } else {
          control.reply("error: unknown request '" + *req + "'");
        }
      }
    }
    std::cout << "antiswing-launch: stopping the graph (" << why << ")\n" << std::flush;
    sup.stop_all();
    std::cout << fmt::format("antiswing-launch: stopped; logs in {}/logs\n", run_dir) << std::flush;
    return sup.clean() ? rt::kExitOk : rt::kExitFailure;
  });
}
