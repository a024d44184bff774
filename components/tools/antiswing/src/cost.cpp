#include "antiswing/tools/cost.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace antiswing::tools {

double tuning_cost(const Metrics& m, double T) {
  auto norm = [](const auto& a) {
    double s = 0.0;
    for (double v : a) s += v * v;
    return std::sqrt(s);
  };
  using C = TuningCost;
  double c = norm(m.rms_pos) / C::kPosScale + norm(m.rms_att_deg) / C::kAttScale +
             norm(m.rms_swing_deg) / C::kSwingScale + m.residual_swing_deg / C::kResidualScale;
  if (!std::isfinite(c)) c = C::kRefusedCost;
  if (m.diverged) c += C::kDivergedCost + C::kDivergedCost * (1.0 - std::min(1.0, m.t_diverged / T));
  return c;
}

std::string tuning_cost_formula() {
  using C = TuningCost;
  return fmt::format(
      "cost = ||RMS pos||/{:g} m + ||RMS att||/{:g} deg + ||RMS swing||/{:g} deg + residual swing/{:g} deg"
      " (+{:g}..{:g} if diverged)",
      C::kPosScale, C::kAttScale, C::kSwingScale, C::kResidualScale, C::kDivergedCost, 2.0 * C::kDivergedCost);
}

std::vector<std::uint64_t> tuning_seeds(int n) {
  std::vector<std::uint64_t> s;
  s.reserve(static_cast<std::size_t>(std::max(0, n)));
  for (int k = 0; k < n; ++k) s.push_back(kFirstTuningSeed + static_cast<std::uint64_t>(k));
  return s;
}

}  // namespace antiswing::tools
