// Flight publisher for the documentation figures (docs/recording.md): flies a scenario in one
// process with the eval (the composed graph in lockstep on the in-memory bus, no DDS,
// antiswing::eval) and publishes the flight on Cyclone DDS as the graph would, so that
// antiswing-record records it: vehicle/state (the true state rebuilt from the eval trace:
// q = set-point + error, qd by finite differences), setpoint, and safety/status from a
// stand-in rule (WARNING while the swing exceeds 10 deg or the tilt 15 deg), because the safety
// monitor does not exist yet. timestamp_sample is the flight time (t0 = 1 s), published at
// `--speed` times real time.
//   antiswing_recording_flight_publisher --scenario config/scenarios/hover_push_wind.yaml
//       --controller config/controller/anti_swing.yaml --speed 2
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"
#include "antiswing/tools/graph_flight.hpp"

namespace bus = antiswing::bus;
namespace rt = antiswing::runtime;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  rt::CommonArgs args;
  CLI::App app{"antiswing recording flight publisher (documentation figures)"};
  rt::add_common_options(app, args);
  std::string scenario_file = "config/scenarios/hover_push_wind.yaml",
              controller_file = "config/controller/anti_swing.yaml", root = ANTISWING_SOURCE_DIR;
  double speed = 1.0, rate = 0.0;
  std::uint64_t seed = 0;
  app.add_option("--scenario", scenario_file, "scenario file (relative to --root)");
  app.add_option("--controller", controller_file, "gains file (relative to --root)");
  app.add_option("--root", root, "repository root");
  app.add_option("--speed", speed, "publish at this many times real time")->check(CLI::PositiveNumber);
  app.add_option("--rate", rate, "controller rate, Hz (0: the gains file's)");
  app.add_option("--seed", seed, "noise seed");
  return rt::run_main("flight-publisher", app, argc, argv, [&] {
    namespace sim = antiswing::sim;
    const auto scenario = antiswing::config::load_file<sim::Scenario>(root + "/" + scenario_file);
    scenario.check();
    auto vehicle = antiswing::config::load_file<sim::VehicleParams>(root + "/" + scenario.vehicle);
    vehicle.check();
    const auto gains = antiswing::config::load_file<antiswing::control::ControllerConfig>(root + "/" + controller_file);
    antiswing::tools::RunOptions ro;
    ro.root = ANTISWING_SOURCE_DIR;
    ro.controller_rate_hz = rate;
    ro.trace_rate_hz = 100.0;
    const auto run = antiswing::tools::run_closed_loop(vehicle, scenario, "anti_swing", gains, seed, ro);

    bus::CycloneParticipant dp(args.domain);
    auto state = dp.publisher(bus::cyclone_topics::kVehicleState);
    auto setpoint = dp.publisher(bus::cyclone_topics::kSetpoint);
    auto safety = dp.publisher(bus::cyclone_topics::kSafetyStatus);
    if (!(state.wait_for_readers(1, 20s) && setpoint.wait_for_readers(1, 20s) && safety.wait_for_readers(1, 20s))) {
      std::fprintf(stderr, "flight-publisher: no reader matched\n");
      return 1;
    }
    const double sp_p[3] = {scenario.setpoint.p_WB[0], scenario.setpoint.p_WB[1], scenario.setpoint.p_WB[2]};
    const double sp_psi = scenario.setpoint.psi_deg * M_PI / 180.0;
    constexpr std::uint64_t kT0 = 1'000'000'000;
    antiswing_msg_Setpoint sp{};
    sp.timestamp_sample = sp.timestamp = kT0;
    for (int i = 0; i < 3; ++i) sp.p_WB[i] = sp_p[i];
    sp.psi = sp_psi;
    setpoint.publish(sp);
    setpoint.flush(5s);
    std::uint8_t last_state = 255;
    double prev_q[8] = {};
    double prev_t = 0.0;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < run.trace.size() && !rt::shutdown_requested(); ++k) {
      const auto& row = run.trace[k];
      antiswing_msg_VehicleState s{};
      s.timestamp_sample = s.timestamp = kT0 + static_cast<std::uint64_t>(std::llround(row.t * 1e9));
      const double deg = M_PI / 180.0;
      const double q[8] = {sp_p[0] + row.e_p.x(),   sp_p[1] + row.e_p.y(),  sp_p[2] + row.e_p.z(),
                           row.att_deg.x() * deg,   row.att_deg.y() * deg,  sp_psi + row.att_deg.z() * deg,
                           row.swing_deg.x() * deg, row.swing_deg.y() * deg};
      for (int i = 0; i < 8; ++i) {
        s.q[i] = q[i];
        s.qd[i] = k == 0 ? 0.0 : (q[i] - prev_q[i]) / (row.t - prev_t);
        prev_q[i] = q[i];
      }
      prev_t = row.t;
      s.pose_valid = s.swing_valid = s.valid = true;
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                std::chrono::duration<double>(row.t / speed)));
      state.publish(s);
      const double swing = std::hypot(row.swing_deg.x(), row.swing_deg.y());
      const double tilt = std::hypot(row.att_deg.x(), row.att_deg.y());
      const std::uint8_t st = (swing > 10.0 || tilt > 15.0) ? 1 : 0;
      if (st != last_state || k % 100 == 0) {
        antiswing_msg_SafetyStatus m{};
        m.timestamp_sample = m.timestamp = s.timestamp_sample;
        m.state = st;
        m.violated_rules = st;
        if (st) std::snprintf(m.reason, sizeof m.reason, "stand-in rule: swing %.1f deg, tilt %.1f deg", swing, tilt);
        safety.publish(m);
        last_state = st;
      }
    }
    state.flush(2s);
    safety.flush(2s);
    std::printf("published %zu states (%s, %.1f s, diverged: %s)\n", run.trace.size(), scenario.name.c_str(),
                run.trace.empty() ? 0.0 : run.trace.back().t, run.metrics.diverged ? "yes" : "no");
    return 0;
  });
}
