// Integration: deploy/graphs/hil.yaml, unchanged, flown end to end by the launcher: the vehicle
// graph's hardware paths (NatNet client, evdev pot from a FIFO, sysfs-shaped PWM) against
// antiswing-simulator in hardware-emulation mode. Armed with `antiswing arm` (Cyclone DDS);
// checked with `antiswing topic echo` and `antiswing safety`: hover held near the 1 m set-point,
// the mixer still ARMED, the monitor not in FAILSAFE or KILL. The graph's paths (runs/hil/...)
// are relative to the repository root, where the launcher runs the components.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <thread>

#include <unistd.h>

#include "child_process.hpp"

namespace {

using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;

constexpr const char* kDomain = "193";

int finish(ChildProcess& p, std::chrono::milliseconds t) {
  const auto rc = p.wait_for_exit(t);
  return rc ? *rc : -1;
}

TEST(HilGraph, FliesTheVehicleGraphAgainstTheEmulatedHardware) {
  const auto run_dir = std::filesystem::path(::testing::TempDir()) / ("antiswing_hil_" + std::to_string(::getpid()));
  ChildProcess launch({LAUNCH_BIN, std::string(ANTISWING_SOURCE_DIR) + "/deploy/graphs/hil.yaml", "--duration", "60",
                       "--root", ANTISWING_SOURCE_DIR, "--run-dir", run_dir.string(), "--domain", kDomain});
  ASSERT_TRUE(launch.wait_for_stdout("antiswing-launch: all components are up", 90s))
      << launch.stdout_text() << launch.stderr_text();

  // The estimator needs a moment on the NatNet and FIFO streams before the monitor is NOMINAL.
  bool armed = false;
  std::string last;
  for (int attempt = 0; attempt < 10 && !armed; ++attempt) {
    ChildProcess arm({TOPIC_BIN, "arm", "--domain", kDomain, "--answer-timeout", "5"});
    const int rc = finish(arm, 30s);
    last = arm.stdout_text() + arm.stderr_text();
    armed = rc == 0;
    if (!armed) std::this_thread::sleep_for(1s);  // a retry period, not a synchronisation
  }
  ASSERT_TRUE(armed) << last << launch.stdout_text();

  // Fly for a few seconds (the scenario's push comes 2 s after release), then look.
  ChildProcess hz({TOPIC_BIN, "hz", "vehicle/state", "--duration", "6", "--domain", kDomain});
  ASSERT_EQ(finish(hz, 30s), 0) << hz.stderr_text();
  ChildProcess echo({TOPIC_BIN, "echo", "vehicle/state", "--count", "1", "--format", "json", "--domain", kDomain});
  ASSERT_EQ(finish(echo, 30s), 0) << echo.stderr_text();
  const auto state = nlohmann::json::parse(echo.stdout_text());
  const double z = state["q"][2].get<double>();
  const double ax = state["q"][6].get<double>(), ay = state["q"][7].get<double>();
  EXPECT_NEAR(z, 1.0, 0.3) << echo.stdout_text() << launch.stdout_text();
  EXPECT_NEAR(state["q"][0].get<double>(), 0.0, 0.5);
  EXPECT_NEAR(state["q"][1].get<double>(), 0.0, 0.5);
  EXPECT_LT(std::hypot(ax, ay), 0.35) << "swing below 20 deg";
  ChildProcess mixer({TOPIC_BIN, "echo", "actuators/status", "--count", "1", "--format", "json", "--domain", kDomain});
  ASSERT_EQ(finish(mixer, 30s), 0) << mixer.stderr_text();
  EXPECT_EQ(nlohmann::json::parse(mixer.stdout_text())["state"], 1) << "still ARMED: " << mixer.stdout_text();
  ChildProcess safety({TOPIC_BIN, "safety", "--once", "--domain", kDomain});
  ASSERT_EQ(finish(safety, 30s), 0) << safety.stderr_text();
  EXPECT_EQ(safety.stdout_text().find("safety: FAILSAFE"), std::string::npos) << safety.stdout_text();
  EXPECT_EQ(safety.stdout_text().find("safety: KILL"), std::string::npos) << safety.stdout_text();
  std::cout << "hil: " << hz.stdout_text().substr(hz.stdout_text().rfind("vehicle/state:")) << "hil: z " << z
            << " m, swing " << std::hypot(ax, ay) * 57.29577951308232 << " deg\n"
            << safety.stdout_text();

  launch.terminate();
  EXPECT_EQ(finish(launch, 30s), 0) << launch.stdout_text();
  std::filesystem::remove_all(run_dir);
}

}  // namespace
