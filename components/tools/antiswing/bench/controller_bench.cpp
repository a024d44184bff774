// One control step of each controller setting, and one whole eval flight of the composed graph
// (deploy/graphs/sim.yaml in lockstep): its speed is the counter x_real_time (simulated
// scenario seconds per wall second; power-up and arming not counted).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/control/factory.hpp"
#include "antiswing/tools/graph_flight.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = ANTISWING_SOURCE_DIR;

antiswing::control::ControllerConfig load(const std::string& name) {
  return antiswing::config::load_file<antiswing::control::ControllerConfig>(kRoot / "config/controller" /
                                                                            (name + ".yaml"));
}

void BM_ControlStep(benchmark::State& st, const std::string& name) {
  auto c = antiswing::control::make_controller(name, load(name));
  antiswing::State8 x;
  x.q << 0.05, -0.03, 0.98, 0.02, -0.01, 0.01, 0.1, -0.05;
  x.qd << 0.1, 0.05, -0.02, 0.2, -0.1, 0.05, 0.5, -0.3;
  antiswing::Setpoint sp;
  sp.p_WB.z() = 1.0;
  for (auto _ : st) {
    auto w = c->update(x, sp, 0.002, {});
    benchmark::DoNotOptimize(w);
    x.q(0) += 1e-9;  // keep the input changing
  }
}
BENCHMARK_CAPTURE(BM_ControlStep, anti_swing, std::string("anti_swing"));
BENCHMARK_CAPTURE(BM_ControlStep, anti_swing_thesis, std::string("anti_swing_thesis"));
BENCHMARK_CAPTURE(BM_ControlStep, anti_swing_no_gamma, std::string("anti_swing_no_gamma"));
BENCHMARK_CAPTURE(BM_ControlStep, adaptive_baseline, std::string("adaptive_baseline"));
BENCHMARK_CAPTURE(BM_ControlStep, pid, std::string("pid"));

void BM_EvalRun20s(benchmark::State& st) {
  const auto scenario =
      antiswing::config::load_file<antiswing::sim::Scenario>(kRoot / "config/scenarios/hover_push_wind.yaml");
  const auto vehicle = antiswing::config::load_file<antiswing::sim::VehicleParams>(kRoot / scenario.vehicle);
  const auto cfg = load("anti_swing");
  antiswing::tools::RunOptions ro;
  ro.root = kRoot;
  ro.record_trace = false;
  for (auto _ : st) {
    auto r = antiswing::tools::run_closed_loop(vehicle, scenario, "anti_swing", cfg, 0, ro);
    benchmark::DoNotOptimize(r);
  }
  st.counters["x_real_time"] = benchmark::Counter(scenario.duration, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_EvalRun20s)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
