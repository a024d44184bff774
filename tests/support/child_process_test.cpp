#include "child_process.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>

#include "process_fixture.hpp"

namespace antiswing::testing {
namespace {
using namespace std::chrono_literals;

TEST(ChildProcess, CapturesOutputAndExitCode) {
  ChildProcess p({"sh", "-c", "echo hello; echo oops >&2; exit 3"});
  EXPECT_EQ(p.wait_for_exit(10s), 3);
  EXPECT_EQ(p.stdout_text(), "hello\n");
  EXPECT_EQ(p.stderr_text(), "oops\n");
}

TEST(ChildProcess, WaitsForOutputAndPassesEnvironment) {
  ChildProcess p({"sh", "-c", "echo value=$ANTISWING_CHILD_TEST; exec sleep 30"}, {"ANTISWING_CHILD_TEST=42"});
  EXPECT_TRUE(p.wait_for_stdout("value=42", 10s));
  EXPECT_TRUE(p.running());
  p.terminate();
  EXPECT_EQ(p.wait_for_exit(10s), 128 + SIGTERM);
}

TEST(ChildProcess, DestructorKillsAChildThatIgnoresSigterm) {
  pid_t pid = -1;
  {
    ChildProcess p({"sh", "-c", "trap '' TERM; echo armed; while :; do sleep 1; done"});
    ASSERT_TRUE(p.wait_for_stdout("armed", 10s));
    pid = p.pid();
  }
  // Reaped by the destructor: the pid no longer names our child.
  EXPECT_NE(::kill(pid, 0), 0);
}

TEST(ChildProcess, ExecFailureIsExitCode127) {
  ChildProcess p({"antiswing-no-such-binary-xyz"});
  EXPECT_EQ(p.wait_for_exit(10s), 127);
}

TEST(ChildProcess, WaitForOutputFailsWhenTheChildExitsWithoutIt) {
  ChildProcess p({"sh", "-c", "echo other"});
  EXPECT_FALSE(p.wait_for_stdout("never", 10s));
}

// What a failed process test prints before its directory goes (ProcessFixture::TearDown): the
// last lines of every *.log under the fixture's directory, each headed by its path there;
// other files are not printed.
class LogTails : public ProcessFixture {};

TEST_F(LogTails, TheLastLinesOfEveryLogUnderTheDirectoryArePrinted) {
  std::filesystem::create_directories(dir_ / "run" / "logs");
  {
    std::ofstream a(dir_ / "run" / "logs" / "estimator.log");
    for (int i = 1; i <= 50; ++i) a << "estimator line " << i << "\n";
    std::ofstream(dir_ / "run" / "logs" / "mixer.log") << "mixer one\nmixer two\n";
    std::ofstream(dir_ / "run" / "config.yaml") << "not a log\n";
  }
  ::testing::internal::CaptureStdout();
  print_log_tails(40);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("---- run/logs/estimator.log (last 40 lines)\n"), std::string::npos) << out;
  EXPECT_NE(out.find("estimator line 11\n"), std::string::npos) << out;
  EXPECT_NE(out.find("estimator line 50\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("estimator line 10\n"), std::string::npos) << out;  // older than the last 40
  EXPECT_NE(out.find("---- run/logs/mixer.log (last 2 lines)\nmixer one\nmixer two\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("not a log"), std::string::npos) << out;
  EXPECT_LT(out.find("estimator.log"), out.find("mixer.log"));  // in path order
}

}  // namespace
}  // namespace antiswing::testing
