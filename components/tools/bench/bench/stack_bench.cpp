// Google Benchmark of the per-tick work of the mixer and the safety monitor (the controller's
// step: controller_bench; the estimator: estimator_core_bench; the plant: simulator_core_bench).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "antiswing/mixer/mixer.hpp"
#include "antiswing/safety/config.hpp"
#include "antiswing/safety/rules_engine.hpp"
#include "antiswing/simulator/plant.hpp"

namespace {

namespace mx = antiswing::mixer;
namespace sf = antiswing::safety;
constexpr std::int64_t kPeriodNs = 4'000'000;  // the monitor's inputs at 250 Hz

/// The simulated vehicle's rotors (the default VehicleParams, as the plant benchmark).
mx::MixerParams vehicle_mixer() {
  const antiswing::sim::VehicleParams veh;
  mx::MixerParams p;
  p.geometry = veh.rotor_geometry();
  p.omega_min = veh.omega_min;
  p.omega_max = veh.omega_max;
  return p;
}

/// Allocates a wrench of `thrust_share` of the maximum thrust and torque `tau_B` (N m) once per
/// iteration, the torque changing a little each time so that nothing is hoisted.
void allocate_loop(benchmark::State& st, double thrust_share, const antiswing::Vector3d& tau_B) {
  mx::Mixer m(vehicle_mixer());
  antiswing::Wrench w;
  w.u1 = thrust_share * m.max_thrust();
  w.tau_B = tau_B;
  for (auto _ : st) {
    benchmark::DoNotOptimize(m.allocate(w));
    w.tau_B.x() += 1e-12;
  }
}

/// One allocation of a hover wrench (no rotor at a limit) with a small, changing torque.
void BM_MixerAllocateHover(benchmark::State& st) { allocate_loop(st, 0.5, antiswing::Vector3d(0.01, -0.02, 0.005)); }
BENCHMARK(BM_MixerAllocateHover);

/// One allocation that saturates (roll/pitch scaled, collective shifted, yaw cut).
void BM_MixerAllocateSaturated(benchmark::State& st) { allocate_loop(st, 0.95, antiswing::Vector3d(5.0, -4.0, 2.0)); }
BENCHMARK(BM_MixerAllocateSaturated);

/// One tick of the safety monitor's rules engine with the default rules: a fresh
/// vehicle/state, IMU sample, pose and swing sample go in, every rule and the state machine
/// are evaluated (update()). Heartbeats of every watched component arrive each 1 s.
void BM_SafetyRulesTick(benchmark::State& st) {
  const sf::SafetyConfig cfg;
  sf::RulesEngine e(cfg);
  std::int64_t t = 0;
  std::uint64_t k = 0;
  sf::StateSample s;
  s.q[2] = 1.0;
  sf::PoseSample p;
  p.p_WB[2] = 1.0;
  sf::SwingSample sw;
  sf::GenericSample imu;
  imu.values = {0.0, 0.0, 9.81, 0.001, 0.0, 0.0};
  for (auto _ : st) {
    t += kPeriodNs;
    const auto ts = static_cast<std::uint64_t>(t);
    if (k++ % 250 == 0) {
      for (const auto& c : cfg.liveness.components) {
        sf::HeartbeatSample hb;
        hb.timestamp_sample = ts;
        hb.name = c.name;
        hb.numbers = {250.0, 0.004, 0.0041, 1e-5};
        e.on_heartbeat(t, hb);
      }
    }
    s.timestamp_sample = ts;
    p.timestamp_sample = ts;
    sw.timestamp_sample = ts;
    imu.timestamp_sample = ts;
    e.on_state(t, s);
    e.on_pose(t, p);
    e.on_swing(t, sw);
    e.on_generic(t, sf::WatchedTopic::kImu, imu);
    benchmark::DoNotOptimize(e.update(t));
  }
}
BENCHMARK(BM_SafetyRulesTick);

}  // namespace
