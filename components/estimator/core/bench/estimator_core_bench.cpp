// Google Benchmark of the estimator core: one IMU update (prediction of both filters), one
// late pose update (insert at the sample time 8 ms back, correct, re-propagate), one swing update.
#include <benchmark/benchmark.h>

#include "antiswing/estimator/estimator.hpp"
#include "antiswing/math/rotation.hpp"

namespace {

using antiswing::Vector2d;
using antiswing::Vector3d;
namespace est = antiswing::estimator;
constexpr std::int64_t kMs = 1'000'000;

/// An estimator that has run 2 s of hover (history full).
est::Estimator warmed(std::int64_t& t) {
  est::Estimator e;
  for (t = 0; t < 2000; ++t) {
    if (t % 2 == 0) e.add_imu({t * kMs, Vector3d(0.001, 0, 0), Vector3d(0, 0, antiswing::math::kGravity)});
    if (t >= 8 && (t - 8) % 8 == 0) e.add_pose({(t - 8) * kMs, Vector3d(0, 0, 1), Eigen::Quaterniond::Identity()});
    if (t >= 10 && t % 5 == 0) e.add_swing({(t - 2) * kMs, Vector2d(0.01, 0.0), std::nullopt});
  }
  return e;
}

void BM_ImuUpdate(benchmark::State& state) {
  std::int64_t t = 0;
  auto e = warmed(t);
  for (auto _ : state) {
    t += 2;
    benchmark::DoNotOptimize(e.add_imu({t * kMs, Vector3d(0.001, 0, 0), Vector3d(0, 0, antiswing::math::kGravity)}));
  }
}
BENCHMARK(BM_ImuUpdate);

void BM_LatePoseUpdate(benchmark::State& state) {
  std::int64_t t = 0;
  auto e = warmed(t);
  for (auto _ : state) {
    state.PauseTiming();
    for (int k = 0; k < 4; ++k) {
      t += 2;
      e.add_imu({t * kMs, Vector3d(0.001, 0, 0), Vector3d(0, 0, antiswing::math::kGravity)});
    }
    state.ResumeTiming();
    benchmark::DoNotOptimize(e.add_pose({(t - 8) * kMs, Vector3d(0, 0, 1), Eigen::Quaterniond::Identity()}));
  }
}
BENCHMARK(BM_LatePoseUpdate);

void BM_EstimateOutput(benchmark::State& state) {
  std::int64_t t = 0;
  const auto e = warmed(t);
  for (auto _ : state) benchmark::DoNotOptimize(e.estimate(t * kMs));
}
BENCHMARK(BM_EstimateOutput);

}  // namespace
