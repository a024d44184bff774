#pragma once
/// A gtest fixture for process-level tests: a private temporary directory for config files,
/// and the check that a process refuses bad input the project's way (exit code 2, exactly
/// one line on stderr naming what was wrong, nothing started).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace antiswing::testing {

/// Steady-clock time in ns: the stamps of the messages a process test publishes.
inline std::uint64_t steady_now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

class ProcessFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("antiswing_" + std::string(info->test_suite_name()) + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  /// A failed test prints the tail of every log its processes wrote under the fixture's
  /// directory (a launcher's run/logs/*.log) before the directory goes: what CI shows of them.
  void TearDown() override {
    if (HasFailure()) print_log_tails(40);
    std::filesystem::remove_all(dir_);
  }

  /// The last `lines` lines of every *.log under the fixture's directory, to stdout.
  void print_log_tails(std::size_t lines) const {
    std::error_code ec;
    std::vector<std::filesystem::path> logs;
    for (auto it = std::filesystem::recursive_directory_iterator(dir_, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_regular_file() && it->path().extension() == ".log") logs.push_back(it->path());
    }
    std::sort(logs.begin(), logs.end());
    for (const auto& log : logs) {
      std::ifstream in(log);
      std::deque<std::string> tail;
      for (std::string line; std::getline(in, line);) {
        tail.push_back(line);
        if (tail.size() > lines) tail.pop_front();
      }
      std::printf("---- %s (last %zu lines)\n", log.lexically_relative(dir_).c_str(), tail.size());
      for (const auto& line : tail) std::printf("%s\n", line.c_str());
    }
    std::fflush(stdout);
  }

  /// Writes `text` to `name` in the fixture's directory; returns its path.
  std::string write_file(const std::string& name, const std::string& text) const {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  /// Runs `bin args...`; expects exit code 2, exactly one line on stderr containing every
  /// string of `parts`, and no "ready" on stdout (the process stopped before running).
  static void expect_bad_input(const std::string& bin, const std::vector<std::string>& args,
                               const std::vector<std::string>& parts) {
    using namespace std::chrono_literals;
    std::vector<std::string> argv{bin};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess p(argv);
    EXPECT_EQ(p.wait_for_exit(20s), 2);
    const std::string& err = p.stderr_text();
    ASSERT_FALSE(err.empty());
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line expected, got:\n" << err;
    for (const auto& part : parts) EXPECT_NE(err.find(part), std::string::npos) << part << " not in: " << err;
    EXPECT_EQ(p.stdout_text().find("ready"), std::string::npos) << "must stop before running";
  }

  std::filesystem::path dir_;
};

/// A ProcessFixture bound to one executable: expect_bad_input(args, parts) runs `kBin`.
///   constexpr char kBin[] = CONTROLLER_BIN;  // the path CMake defines for the test
///   using ControllerProcess = antiswing::testing::ProcessFixtureFor<kBin>;
template <const char* kBin>
class ProcessFixtureFor : public ProcessFixture {
 protected:
  static void expect_bad_input(const std::vector<std::string>& args, const std::vector<std::string>& parts) {
    ProcessFixture::expect_bad_input(kBin, args, parts);
  }
};

}  // namespace antiswing::testing
