#pragma once
/// The one definition of the tuning cost and of the tuning seeds (tune.hpp, `antiswing
/// tune`, the header of every tuned file). Scalar cost of one run:
///   ||rms_pos|| / kPosScale + ||rms_att|| / kAttScale + ||rms_swing|| / kSwingScale
///   + residual_swing / kResidualScale
/// (a non-finite sum counts as kRefusedCost); a diverged run costs
///   kDivergedCost + kDivergedCost (1 - t_diverged / T) on top.
#include <cstdint>
#include <string>
#include <vector>

#include "antiswing/tools/metrics.hpp"

namespace antiswing::tools {

struct TuningCost {
  static constexpr double kPosScale = 0.05;      ///< m
  static constexpr double kAttScale = 5.0;       ///< deg
  static constexpr double kSwingScale = 5.0;     ///< deg
  static constexpr double kResidualScale = 2.0;  ///< deg
  static constexpr double kDivergedCost = 100.0;
  /// Cost of a run whose metrics are not finite, or of gains the controller refuses.
  static constexpr double kRefusedCost = 1e3;
};

/// Scalar tuning cost of one run (formula above); `scenario_duration` T in s.
double tuning_cost(const Metrics& m, double scenario_duration);

/// The formula as one line for humans (the header of a tuned file, docs/eval.md).
std::string tuning_cost_formula();

/// First tuning seed; the tuning seeds are kFirstTuningSeed, kFirstTuningSeed + 1, ...,
/// disjoint from the evaluation seeds (0, 1, ...).
inline constexpr std::uint64_t kFirstTuningSeed = 10001;
/// The default number of tuning seeds per evaluation.
inline constexpr int kDefaultTuningSeeds = 3;

/// The first `n` tuning seeds.
std::vector<std::uint64_t> tuning_seeds(int n = kDefaultTuningSeeds);

}  // namespace antiswing::tools
