#include <gtest/gtest.h>

#include <sys/mman.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "antiswing/bus/fake_bus.hpp"
#include "antiswing/runtime/filesystem.hpp"
#include "antiswing/runtime/heartbeat.hpp"
#include "antiswing/runtime/lock_memory.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/shutdown.hpp"

namespace antiswing::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(FixedRateLoop, RunsOnScheduleWhenTheWorkFitsThePeriod) {
  ManualClock clock(5 * kMs);
  FixedRateLoop loop(clock, 100.0);  // 10 ms
  std::vector<std::int64_t> starts;
  loop.run(
      [&](std::int64_t t) {
        starts.push_back(t);
        clock.advance(3 * kMs);
      },
      [] { return true; }, 5);
  EXPECT_EQ(starts, (std::vector<std::int64_t>{5 * kMs, 15 * kMs, 25 * kMs, 35 * kMs, 45 * kMs}));
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.iterations, 5u);
  EXPECT_EQ(s.overruns, 0u);
  EXPECT_DOUBLE_EQ(s.period_mean_s, 0.010);
  EXPECT_DOUBLE_EQ(s.period_min_s, 0.010);
  EXPECT_DOUBLE_EQ(s.period_max_s, 0.010);
  EXPECT_NEAR(s.period_jitter_s, 0.0, 1e-15);
}

TEST(FixedRateLoop, CountsOverrunsAndSkipsMissedStartsInsteadOfBursting) {
  ManualClock clock(0);
  FixedRateLoop loop(clock, 100.0);  // 10 ms
  // Work durations per tick: the third tick takes 25 ms (overrun).
  const std::vector<std::int64_t> work{2 * kMs, 2 * kMs, 25 * kMs, 2 * kMs, 2 * kMs};
  std::vector<std::int64_t> starts;
  std::size_t k = 0;
  loop.run(
      [&](std::int64_t t) {
        starts.push_back(t);
        clock.advance(work[k++]);
      },
      [] { return true; }, work.size());
  // Tick 2 starts at 20 ms, ends at 45 ms > 30 ms: next start 45 + 10 = 55 ms, then 65, 75.
  EXPECT_EQ(starts, (std::vector<std::int64_t>{0, 10 * kMs, 20 * kMs, 55 * kMs, 65 * kMs}));
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.overruns, 1u);
  EXPECT_EQ(s.iterations, 5u);
  // Periods 10, 10, 35, 10 ms: mean 16.25 ms, population std sqrt(mean of squared deviations).
  EXPECT_NEAR(s.period_mean_s, 0.01625, 1e-12);
  EXPECT_NEAR(s.period_max_s, 0.035, 1e-12);
  EXPECT_NEAR(s.period_min_s, 0.010, 1e-12);
  const double m = 0.01625;
  const double var = (3 * (0.010 - m) * (0.010 - m) + (0.035 - m) * (0.035 - m)) / 4.0;
  EXPECT_NEAR(s.period_jitter_s, std::sqrt(var), 1e-12);
}

TEST(FixedRateLoop, StopsWhenKeepRunningTurnsFalse) {
  ManualClock clock;
  FixedRateLoop loop(clock, 1000.0);
  int n = 0;
  loop.run([&](std::int64_t) { ++n; }, [&] { return n < 7; });
  EXPECT_EQ(n, 7);
}

TEST(FixedRateLoop, RejectsNonPositiveOrNonFiniteRates) {
  ManualClock clock;
  EXPECT_THROW(FixedRateLoop(clock, 0.0), std::invalid_argument);
  EXPECT_THROW(FixedRateLoop(clock, -5.0), std::invalid_argument);
  EXPECT_THROW(FixedRateLoop(clock, std::nan("")), std::invalid_argument);
}

TEST(Shutdown, SigtermSetsTheFlag) {
  reset_shutdown_flag();
  install_shutdown_handlers();
  EXPECT_FALSE(shutdown_requested());
  std::raise(SIGTERM);
  EXPECT_TRUE(shutdown_requested());
  reset_shutdown_flag();
  std::raise(SIGINT);
  EXPECT_TRUE(shutdown_requested());
  reset_shutdown_flag();
}

TEST(Heartbeat, PublishesAtItsPeriodWithTheLoopStatistics) {
  bus::FakeBus bus;
  Heartbeat hb(bus, "controller", 250.0, 1.0);
  LoopStats st;
  st.iterations = 10;
  st.overruns = 2;
  st.period_mean_s = 0.004;
  EXPECT_TRUE(hb.update(0, st, Health::kOk, 0));
  EXPECT_FALSE(hb.update(999 * kMs, st, Health::kOk, 0));
  EXPECT_TRUE(hb.update(1000 * kMs, st, Health::kDegraded, 3));
  hb.publish_stopping(1100 * kMs, st, 3);
  const auto all = bus.published(bus::topics::kComponentStatus);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(bus::get_text(all[1].name()), "controller");
  EXPECT_EQ(all[1].rate_hz(), 250.0);
  EXPECT_EQ(all[1].overruns(), 2u);
  EXPECT_EQ(all[1].iterations(), 10u);
  EXPECT_EQ(all[1].period_mean_s(), 0.004);
  EXPECT_EQ(all[1].rejected_inputs(), 3u);
  EXPECT_EQ(all[1].health(), msg::HEALTH_DEGRADED);
  EXPECT_EQ(all[1].timestamp(), 1000u * kMs);
  EXPECT_EQ(all[2].health(), msg::HEALTH_STOPPING);
}

TEST(Filesystem, NamesTheCommonKindsAndTellsMemoryFromDisk) {
  EXPECT_EQ(filesystem_name(0x01021994), "tmpfs");
  EXPECT_EQ(filesystem_name(0xEF53), "ext4");
  EXPECT_EQ(filesystem_name(0x58465342), "xfs");
  EXPECT_EQ(filesystem_name(0x12345), "0x12345");
  EXPECT_TRUE(is_memory_filesystem(0x01021994));   // tmpfs
  EXPECT_TRUE(is_memory_filesystem(0x858458f6));   // ramfs
  EXPECT_TRUE(is_memory_filesystem(0x62656572));   // sysfs
  EXPECT_FALSE(is_memory_filesystem(0xEF53));      // ext4
  EXPECT_FALSE(is_memory_filesystem(0x794c7630));  // overlay (on a disk)
}

// A path that does not exist yet (the directory the mixer creates) is judged by its nearest
// existing ancestor: /dev/shm is tmpfs, /sys sysfs.
TEST(Filesystem, APathNotCreatedYetIsJudgedByItsNearestExistingAncestor) {
  const auto shm = filesystem_of("/dev/shm/antiswing-test-not-there/pwm/pwmchip0");
  ASSERT_TRUE(shm.has_value());
  EXPECT_EQ(shm->checked, std::filesystem::path("/dev/shm"));
  EXPECT_EQ(shm->name, "tmpfs");
  EXPECT_TRUE(shm->memory);
  EXPECT_FALSE(emulation_path_warning("pwm.root", "/dev/shm/antiswing-test-not-there/pwm").has_value());
  const auto sys = filesystem_of("/sys/class");
  ASSERT_TRUE(sys.has_value());
  EXPECT_EQ(sys->name, "sysfs");
}

// The build tree is on whatever the machine has: when that is a disk filesystem, a directory
// there standing in for sysfs is named in one warning line with its key and filesystem.
TEST(Filesystem, AnEmulationPathOnADiskFilesystemIsWarnedAbout) {
  const auto here = filesystem_of(std::filesystem::current_path());
  ASSERT_TRUE(here.has_value());
  const auto w = emulation_path_warning("pwm.root", std::filesystem::current_path() / "not-there" / "pwm");
  if (here->memory) {
    EXPECT_FALSE(w.has_value()) << *w;
    return;
  }
  ASSERT_TRUE(w.has_value()) << here->name;
  EXPECT_NE(w->find("pwm.root "), std::string::npos) << *w;
  EXPECT_NE(w->find("is on " + here->name + ", not on a memory filesystem"), std::string::npos) << *w;
}

}  // namespace
}  // namespace antiswing::runtime

namespace {
/// VmLck of this process, kB (/proc/self/status), -1 when unreadable.
long locked_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}
}  // namespace

// The launcher's lock_memory (ANTISWING_LOCK_MEMORY=1) locks the process's pages where the
// process may, and says so where it may not; any other value does nothing.
TEST(LockMemory, OnlyOneRequestsItAndAnAppliedLockShowsInVmLck) {
  using antiswing::runtime::apply_lock_memory_request;
  for (const char* v : {static_cast<const char*>(nullptr), "", "0", "yes"}) {
    const auto r = apply_lock_memory_request(v);
    EXPECT_FALSE(r.requested);
    EXPECT_TRUE(r.message.empty());
  }
  EXPECT_EQ(locked_kb(), 0) << "nothing locked before the request";
  const auto r = apply_lock_memory_request("1");
  EXPECT_TRUE(r.requested);
  if (r.applied) {
    EXPECT_GT(locked_kb(), 0) << r.message;
    EXPECT_EQ(::munlockall(), 0);
  } else {
    EXPECT_NE(r.message.find("lock_memory requested but not applied: "), std::string::npos) << r.message;
    EXPECT_EQ(locked_kb(), 0);
  }
}
