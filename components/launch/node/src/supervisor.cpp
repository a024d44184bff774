#include "antiswing/launch/supervisor.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

namespace antiswing::launch {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

int scheduler_policy(const std::string& s) {
  if (s == "fifo") return SCHED_FIFO;
  if (s == "rr") return SCHED_RR;
  return SCHED_OTHER;
}

/// Async-signal-safe write of a message to fd 2 (used between fork and exec).
void child_say(const char* s) {
  const ssize_t n = ::write(2, s, std::strlen(s));
  (void)n;
}

std::string state_exit_text(int code) {
  if (code > 128) return fmt::format("killed by signal {} ({})", code - 128, ::strsignal(code - 128));
  return fmt::format("exit code {}", code);
}

}  // namespace

std::string resolve_binary(const ComponentSpec& c, const std::string& bin_dir) {
  if (c.binary.find('/') != std::string::npos) return c.binary;
  return (fs::path(bin_dir) / c.binary).string();
}

std::vector<std::string> command_line(const ComponentSpec& c, const SupervisorOptions& opt) {
  std::vector<std::string> argv{resolve_binary(c, opt.bin_dir)};
  if (const KindInfo* k = find_kind(c.kind); k != nullptr && !k->subcommand.empty()) {
    argv.emplace_back(k->subcommand);
  }
  if (!c.config.empty()) {
    const fs::path p(c.config);
    argv.insert(argv.end(), {"--config", p.is_absolute() ? p.string() : (fs::path(opt.root) / p).string()});
  }
  argv.insert(argv.end(), {"--domain", std::to_string(opt.domain)});
  argv.insert(argv.end(), c.args.begin(), c.args.end());
  return argv;
}

Supervisor::Supervisor(const GraphSpec& g, std::vector<std::size_t> order, SupervisorOptions opt, std::ostream& out)
    : graphs_{g}, g_(&graphs_.back()), order_(std::move(order)), opt_(std::move(opt)), out_(out) {
  children_.resize(g_->components.size());
  for (std::size_t i = 0; i < g_->components.size(); ++i) children_[i].spec = &g_->components[i];
  fs::create_directories(fs::path(opt_.run_dir) / "logs");
}

Supervisor::~Supervisor() { stop_all(); }

Supervisor::Child* Supervisor::find(const std::string& name) {
  for (auto& c : children_) {
    if (c.spec->name == name) return &c;
  }
  return nullptr;
}

bool Supervisor::spawn(Child& c) {
  const auto argv_s = command_line(*c.spec, opt_);
  std::vector<char*> argv;
  argv.reserve(argv_s.size() + 1);
  for (const auto& a : argv_s) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  const RealtimeSpec& rt = c.spec->realtime;
  // Prepared before fork: only async-signal-safe calls in the child.
  const std::string rt_fail =
      fmt::format("antiswing-launch: realtime: {} priority {} not applied: ", rt.scheduler, rt.priority);
  const std::string aff_fail = "antiswing-launch: realtime: CPU affinity not applied: ";
  const std::string exec_fail = fmt::format("antiswing-launch: cannot execute {}: ", argv_s[0]);
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  for (double cpu : rt.cpus) CPU_SET(static_cast<int>(cpu), &cpus);
  const std::string root = opt_.root;
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);  // SIGINT on the terminal reaches the launcher only: it stops the graph in order
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(126);  // the launcher died before prctl
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    if (!root.empty() && ::chdir(root.c_str()) != 0) child_say("antiswing-launch: cannot enter the root directory\n");
    const auto say_errno = [](const std::string& what) {
      const char* e = std::strerror(errno);
      child_say(what.c_str());
      child_say(e);
      child_say("\n");
    };
    if (rt.scheduler != "other") {
      sched_param sp{};
      sp.sched_priority = static_cast<int>(rt.priority);
      if (::sched_setscheduler(0, scheduler_policy(rt.scheduler), &sp) != 0) {
        say_errno(rt_fail);
      }
    }
    if (!rt.cpus.empty() && ::sched_setaffinity(0, sizeof(cpus), &cpus) != 0) {
      say_errno(aff_fail);
    }
    if (rt.lock_memory) ::setenv("ANTISWING_LOCK_MEMORY", "1", 1);
    ::execv(argv[0], argv.data());
    say_errno(exec_fail);
    ::_exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  ::fcntl(out[0], F_SETFL, O_NONBLOCK);
  ::fcntl(err[0], F_SETFL, O_NONBLOCK);
  c.pid = pid;
  c.out_fd = out[0];
  c.err_fd = err[0];
  c.ready = false;
  c.last_exit.reset();
  c.started = Clock::now();
  c.state = State::kStarting;
  if (c.log_fd < 0) {
    const std::string log = (fs::path(opt_.run_dir) / "logs" / (c.spec->name + ".log")).string();
    c.log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  }
  std::string cmd;
  for (const auto& a : argv_s) cmd += (cmd.empty() ? "" : " ") + a;
  out_ << fmt::format("antiswing-launch: started {} (pid {}): {}\n", c.spec->name, pid, cmd) << std::flush;
  return true;
}

void Supervisor::emit(Child& c, std::string& buf, const char* data, std::size_t n, bool flush) {
  if (c.log_fd >= 0 && n > 0) {
    const ssize_t w = ::write(c.log_fd, data, n);
    (void)w;
  }
  buf.append(data, n);
  const KindInfo* kind = find_kind(c.spec->kind);
  const bool ready_by_line = kind != nullptr && !kind->ready_stdout.empty() && &buf == &c.out_buf;
  std::size_t start = 0;
  for (std::size_t nl; (nl = buf.find('\n', start)) != std::string::npos; start = nl + 1) {
    const std::string_view line = std::string_view(buf).substr(start, nl - start);
    out_ << '[' << c.spec->name << "] " << line << '\n';
    if (ready_by_line && line == kind->ready_stdout && c.pid > 0 && !c.ready) set_ready(c);
  }
  buf.erase(0, start);
  if (flush && !buf.empty()) {
    out_ << '[' << c.spec->name << "] " << buf << '\n';
    buf.clear();
  }
  out_.flush();
}

void Supervisor::drain(Child& c, bool all) {
  char tmp[4096];
  for (int* fd : {&c.out_fd, &c.err_fd}) {
    std::string& buf = fd == &c.out_fd ? c.out_buf : c.err_buf;
    while (*fd >= 0) {
      const ssize_t n = ::read(*fd, tmp, sizeof(tmp));
      if (n > 0) {
        emit(c, buf, tmp, static_cast<std::size_t>(n), false);
        continue;
      }
      if (n == 0 || (errno != EAGAIN && errno != EINTR)) {  // end of the pipe
        emit(c, buf, nullptr, 0, true);
        ::close(*fd);
        *fd = -1;
      }
      if (n < 0 && errno == EINTR) continue;
      break;
    }
    if (all && *fd >= 0) emit(c, buf, nullptr, 0, true);
  }
}

bool Supervisor::reap(Child& c, bool block, std::chrono::milliseconds wait) {
  if (c.pid <= 0) return true;
  const auto deadline = Clock::now() + wait;
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) {
      c.last_exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      drain(c, true);
      c.pid = -1;
      return true;
    }
    if (!block || Clock::now() >= deadline) return false;
    drain(c, false);
    std::this_thread::sleep_for(10ms);
  }
}

void Supervisor::stop(Child& c) {
  if (c.pid > 0) {
    ::kill(c.pid, SIGTERM);
    const auto grace = std::chrono::milliseconds(static_cast<std::int64_t>(opt_.stop_grace_s * 1000.0));
    if (!reap(c, true, grace)) {
      out_ << fmt::format("antiswing-launch: {} (pid {}) did not stop within {} s: SIGKILL\n", c.spec->name, c.pid,
                          opt_.stop_grace_s);
      ::kill(c.pid, SIGKILL);
      reap(c, true, 5s);
    }
    out_ << fmt::format("antiswing-launch: stopped {} ({})\n", c.spec->name,
                        c.last_exit ? state_exit_text(*c.last_exit) : "not reaped")
         << std::flush;
  }
  drain(c, true);
  if (c.state != State::kFailed) c.state = State::kStopped;
  c.ready = false;
}

void Supervisor::mark_ready(const std::string& status_name, std::int64_t timestamp_ns) {
  for (auto& c : children_) {
    const std::int64_t started_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(c.started.time_since_epoch()).count();
    if (c.spec->name == status_name && c.pid > 0 && !c.ready && timestamp_ns >= started_ns) set_ready(c);
  }
}

void Supervisor::set_ready(Child& c) {
  c.ready = true;
  c.state = State::kUp;
  const double s = std::chrono::duration<double>(Clock::now() - c.started).count();
  out_ << fmt::format("antiswing-launch: {} is up ({:.2f} s)\n", c.spec->name, s) << std::flush;
}

pid_t Supervisor::pid_of(const std::string& name) const {
  for (const auto& c : children_) {
    if (c.spec->name == name) return c.pid;
  }
  return -1;
}

bool Supervisor::wait_up(Child& c, const std::function<void(std::chrono::milliseconds)>& pump) {
  const auto deadline = c.started + std::chrono::milliseconds(static_cast<std::int64_t>(c.spec->ready_timeout_s * 1e3));
  while (!c.ready) {
    pump(20ms);
    for (auto& other : children_) drain(other, false);
    if (reap(c, false, 0ms)) {
      why_ = fmt::format("{} exited while starting ({})", c.spec->name, state_exit_text(*c.last_exit));
      return false;
    }
    if (Clock::now() > deadline) {
      why_ = fmt::format("{} did not publish component/status within {} s", c.spec->name, c.spec->ready_timeout_s);
      return false;
    }
  }
  return true;
}

bool Supervisor::start_all(const std::function<void(std::chrono::milliseconds)>& pump) {
  for (std::size_t i : order_) {
    Child& c = children_[i];
    spawn(c);
    if (!wait_up(c, pump)) {
      out_ << "antiswing-launch: " << why_ << ": stopping the graph\n";
      c.state = State::kFailed;
      clean_ = false;
      stop_all();
      return false;
    }
  }
  return true;
}

bool Supervisor::tick(Clock::time_point now) {
  bool keep_going = true;
  for (auto& c : children_) {
    drain(c, false);
    if (c.state == State::kBackoff && now >= c.backoff_until) {
      ++c.restarts;
      spawn(c);
      continue;
    }
    if (c.pid <= 0 || !reap(c, false, 0ms)) continue;
    if (stopping_) continue;
    const std::string how = state_exit_text(*c.last_exit);
    const RestartPolicy& p = c.spec->restart;
    clean_ = false;
    if (p.policy == "stop_graph") {
      why_ = fmt::format("{} exited ({}); its policy stops the graph", c.spec->name, how);
      out_ << "antiswing-launch: " << why_ << "\n";
      c.state = State::kFailed;
      keep_going = false;
    } else if (p.policy == "respawn" && c.restarts < p.max_restarts) {
      double delay = p.backoff_s;
      for (std::int64_t k = 0; k < c.restarts; ++k) delay *= 2.0;
      delay = std::min(delay, p.backoff_max_s);
      c.state = State::kBackoff;
      c.backoff_until = now + std::chrono::milliseconds(static_cast<std::int64_t>(delay * 1e3));
      out_ << fmt::format("antiswing-launch: {} exited ({}); respawn {}/{} in {} s\n", c.spec->name, how,
                          c.restarts + 1, p.max_restarts, delay);
    } else {
      c.state = State::kFailed;
      out_ << fmt::format("antiswing-launch: {} exited ({}); {}; it stays stopped\n", c.spec->name, how,
                          p.policy == "respawn" ? "respawn limit reached" : "policy ignore");
    }
    out_.flush();
  }
  return keep_going;
}

bool Supervisor::restart(const std::string& name, const std::function<void(std::chrono::milliseconds)>& pump) {
  Child* c = find(name);
  if (c == nullptr) return false;
  out_ << "antiswing-launch: restarting " << name << "\n";
  stop(*c);
  spawn(*c);
  if (!wait_up(*c, pump)) {
    out_ << "antiswing-launch: " << why_ << "\n";
    c->state = State::kFailed;
    clean_ = false;
    return false;
  }
  return true;
}

std::vector<std::size_t> Supervisor::safe_stop_order() const {
  // Mixers first (the rotors stop before what drives them), then reverse start order.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (children_[i].spec->kind == "mixer") order.push_back(i);
  }
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
    if (std::find(order.begin(), order.end(), *it) == order.end()) order.push_back(*it);
  }
  return order;
}

bool Supervisor::swap(const GraphSpec& next, std::vector<std::size_t> next_order,
                      const std::function<void(std::chrono::milliseconds)>& pump, GraphDiff* diff) {
  const GraphDiff d = diff_graphs(*g_, next);
  if (diff != nullptr) *diff = d;
  const auto listed = [](const std::vector<std::string>& names, const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  out_ << fmt::format("antiswing-launch: swap to graph '{}': stop [{}], start [{}], keep [{}]\n", next.name,
                      fmt::join(d.stop, ", "), fmt::join(d.start, ", "), fmt::join(d.keep, ", "))
       << std::flush;
  for (std::size_t i : safe_stop_order()) {
    Child& c = children_[i];
    if (!listed(d.stop, c.spec->name)) continue;
    stop(c);
    if (c.log_fd >= 0) {
      ::close(c.log_fd);
      c.log_fd = -1;
    }
  }
  graphs_.push_back(next);
  g_ = &graphs_.back();
  std::vector<Child> fresh(g_->components.size());
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    const std::string& name = g_->components[i].name;
    if (listed(d.keep, name)) {
      if (Child* old = find(name)) fresh[i] = std::move(*old);
    }
    fresh[i].spec = &g_->components[i];
  }
  children_ = std::move(fresh);
  order_ = std::move(next_order);
  for (std::size_t i : order_) {
    Child& c = children_[i];
    if (!listed(d.start, c.spec->name)) continue;
    spawn(c);
    if (!wait_up(c, pump)) {
      out_ << "antiswing-launch: " << why_ << "\n";
      c.state = State::kFailed;
      clean_ = false;
      return false;
    }
  }
  return true;
}

void Supervisor::stop_all() {
  stopping_ = true;
  const std::vector<std::size_t> order = safe_stop_order();
  for (std::size_t i : order) stop(children_[i]);
  for (auto& c : children_) {
    if (c.log_fd >= 0) {
      ::close(c.log_fd);
      c.log_fd = -1;
    }
  }
}

}  // namespace antiswing::launch
