// The evdev path in simulation, end to end: antiswing-simulator writes its pot samples as
// input_event frames into a FIFO (swing_fifo.path) and publishes mocap/pose; antiswing-swing-sensor
// reads the FIFO as its device and the attitude from mocap/pose. With the vehicle held yawed
// by 60 deg and the payload at alpha = (12, -7) deg, the pot sees other (body-frame) angles;
// payload/swing must give back the world-frame alpha of sim/ground_truth. Domain 173.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "antiswing/bus/fastdds_bus.hpp"
#include "child_process.hpp"
#include "process_fixture.hpp"

namespace {
using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;
namespace topics = antiswing::bus::topics;
constexpr double kDeg = M_PI / 180.0;

class SwingSimFifo : public antiswing::testing::ProcessFixture {};

TEST_F(SwingSimFifo, SimulatorPotFramesThroughTheFifoGiveTheTrueWorldSwing) {
  constexpr int kDomain = 173;
  antiswing::bus::FastDdsBus bus(kDomain, "swing_sim_fifo_test");
  auto swing_sub = bus.subscriber(topics::kSwing);
  auto truth_sub = bus.subscriber(topics::kSimGroundTruth);
  const std::string fifo = (dir_ / "pot").string();
  const std::string scenario = write_file("held.yaml",
                                          "name: held\nvehicle: config/vehicle/q450.yaml\nduration: 60.0\n"
                                          "initial:\n  p_WB: [0.0, 0.0, 1.0]\n  euler_deg: [0.0, 0.0, 60.0]\n"
                                          "  alpha_deg: [12.0, -7.0]\n");
  const std::string sim_cfg = write_file("sim.yaml", "scenario: " + scenario + "\nbase_dir: " + ANTISWING_SOURCE_DIR +
                                                         "\npublish_mocap_pose: true\nnatnet:\n  enabled: false\n"
                                                         "swing_fifo:\n  path: " +
                                                         fifo + "\n");
  const std::string swing_cfg = write_file(
      "swing.yaml", "source: evdev\ndevice_path: " + fifo + "\nattitude_source: mocap_pose\nreconnect_min_s: 0.02\n");
  ChildProcess sim({SIMULATOR_BIN, "--config", sim_cfg, "--domain", std::to_string(kDomain), "--log-level", "warn"});
  ASSERT_TRUE(sim.wait_for_stdout("ready", 20s)) << sim.stderr_text();
  ChildProcess sensor({SWING_SENSOR_BIN, "--config", swing_cfg, "--domain", std::to_string(kDomain)});
  ASSERT_TRUE(sensor.wait_for_stdout("ready", 20s)) << sensor.stderr_text();

  ASSERT_TRUE(truth_sub.wait_for_sample(20s)) << sim.stderr_text();
  const double ax = truth_sub.latest().q()[6], ay = truth_sub.latest().q()[7];
  EXPECT_NEAR(ax, 12.0 * kDeg, 1e-9) << "held at the initial state";
  constexpr int kWarmup = 40;  // 0.2 s of pot frames at 200 Hz
  int warmup = 0;
  int valid = 0;
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (valid < 50 && std::chrono::steady_clock::now() < end) {
    if (!swing_sub.wait_for_sample(100ms)) continue;
    const auto& s = swing_sub.latest();
    if (!s.valid()) continue;
    // The first samples after the sensor starts carry the angle/rate filter's start-up
    // transient (its rate state starts at 0 and the first frames may arrive in a burst when the
    // machine is loaded); the check is on the settled output.
    if (++warmup <= kWarmup) continue;
    ++valid;
    // The pot's quantum is 0.088 deg, its noise 0.1 deg, the mocap attitude noise 0.1 deg.
    EXPECT_NEAR(s.alpha_x(), ax, 0.6 * kDeg);
    EXPECT_NEAR(s.alpha_y(), ay, 0.6 * kDeg);
    // The payload is held still: the rate estimate is noise only. Its RMS is ~3 deg/s on this
    // pot (docs/swing_sensor.md); 20 deg/s is ~6 sigma, so 50 samples stay inside it.
    EXPECT_LT(std::abs(s.alpha_x_rate()), 20.0 * kDeg);
    // Stamped with the simulator's sample time (CLOCK_MONOTONIC, through the input_event), not late.
    EXPECT_LE(s.timestamp_sample(), s.timestamp());
    EXPECT_LT(s.timestamp() - s.timestamp_sample(), 50'000'000u);
  }
  EXPECT_EQ(valid, 50) << sensor.stderr_text();
  EXPECT_EQ(sensor.stderr_text().find("event stamp"), std::string::npos) << "no clock mismatch";
  sensor.terminate();
  sim.terminate();
  EXPECT_EQ(sensor.wait_for_exit(10s), 0) << sensor.stderr_text();
  EXPECT_EQ(sim.wait_for_exit(10s), 0) << sim.stderr_text();
}

}  // namespace
