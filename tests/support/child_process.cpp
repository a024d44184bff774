#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <utility>

extern char** environ;

namespace antiswing::testing {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kKillGrace{1000};

std::vector<std::string> merged_environment(std::vector<std::string> extra) {
  std::vector<std::string> out;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string_view cur(*e);
    const auto name = cur.substr(0, cur.find('='));
    bool replaced = false;
    for (const auto& x : extra) replaced = replaced || x.substr(0, x.find('=')) == name;
    if (!replaced) out.emplace_back(cur);
  }
  out.insert(out.end(), std::make_move_iterator(extra.begin()), std::make_move_iterator(extra.end()));
  return out;
}

}  // namespace

ChildProcess::ChildProcess(std::vector<std::string> argv, std::vector<std::string> env) {
  if (argv.empty()) throw std::invalid_argument("ChildProcess: empty argv");
  // Everything the child needs is built before fork: after fork only async-signal-safe calls.
  const std::vector<std::string> envs = merged_environment(std::move(env));
  std::vector<char*> c_argv;
  c_argv.reserve(argv.size() + 1);
  for (auto& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  std::vector<char*> c_env;
  c_env.reserve(envs.size() + 1);
  for (const auto& e : envs) c_env.push_back(const_cast<char*>(e.c_str()));
  c_env.push_back(nullptr);

  int out_pipe[2];
  int err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0) throw std::runtime_error("ChildProcess: pipe failed");
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    throw std::runtime_error("ChildProcess: pipe failed");
  }
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("ChildProcess: fork failed");
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // parent already gone
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    execvpe(c_argv[0], c_argv.data(), c_env.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  out_fd_ = out_pipe[0];
  err_fd_ = err_pipe[0];
  fcntl(out_fd_, F_SETFL, O_NONBLOCK);
  fcntl(err_fd_, F_SETFL, O_NONBLOCK);
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !exit_code_) {
    kill(pid_, SIGTERM);
    const auto end = Clock::now() + kKillGrace;
    while (!reap(false) && Clock::now() < end) pump(std::chrono::milliseconds(10));
    if (!exit_code_) {
      kill(pid_, SIGKILL);
      reap(true);
    }
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

void ChildProcess::pump(std::chrono::milliseconds wait) {
  pollfd fds[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
  const int n = poll(fds, 2, static_cast<int>(wait.count()));
  if (n <= 0) return;
  char buf[4096];
  for (int i = 0; i < 2; ++i) {
    if ((fds[i].revents & (POLLIN | POLLHUP)) == 0) continue;
    std::string& dst = i == 0 ? out_ : err_;
    for (;;) {
      const ssize_t r = read(fds[i].fd, buf, sizeof buf);
      if (r <= 0) break;
      dst.append(buf, static_cast<std::size_t>(r));
    }
  }
}

bool ChildProcess::reap(bool block) {
  if (exit_code_) return true;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, block ? 0 : WNOHANG);
  if (r != pid_) return false;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  // Collect what is left in the pipes.
  pump(std::chrono::milliseconds(0));
  return true;
}

bool ChildProcess::wait_for(const std::string& buf, std::string_view needle, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  for (;;) {
    pump(std::chrono::milliseconds(0));
    if (buf.find(needle) != std::string::npos) return true;
    if (reap(false)) {
      pump(std::chrono::milliseconds(0));
      return buf.find(needle) != std::string::npos;
    }
    if (Clock::now() >= end) return false;
    pump(std::chrono::milliseconds(10));
  }
}

bool ChildProcess::wait_for_stdout(std::string_view needle, std::chrono::milliseconds timeout) {
  return wait_for(out_, needle, timeout);
}
bool ChildProcess::wait_for_stderr(std::string_view needle, std::chrono::milliseconds timeout) {
  return wait_for(err_, needle, timeout);
}

std::optional<int> ChildProcess::wait_for_exit(std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!reap(false)) {
    if (Clock::now() >= end) return std::nullopt;
    pump(std::chrono::milliseconds(10));
  }
  // Drain until EOF so the output is complete.
  for (int i = 0; i < 100; ++i) {
    const std::size_t before = out_.size() + err_.size();
    pump(std::chrono::milliseconds(5));
    if (out_.size() + err_.size() == before) break;
  }
  return exit_code_;
}

void ChildProcess::terminate() {
  if (pid_ > 0 && !exit_code_) kill(pid_, SIGTERM);
}

bool ChildProcess::running() { return !reap(false); }

const std::string& ChildProcess::stdout_text() {
  pump(std::chrono::milliseconds(0));
  return out_;
}
const std::string& ChildProcess::stderr_text() {
  pump(std::chrono::milliseconds(0));
  return err_;
}

}  // namespace antiswing::testing
