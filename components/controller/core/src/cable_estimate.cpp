#include "antiswing/control/cable_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "antiswing/math/rotation.hpp"

namespace antiswing::control {

void visit_config(config::Visitor& v, CableEstimateParams& c) {
  using config::field;
  field(v, "nominal", c.nominal,
        {.unit = "m", .min = 0.01, .max = 20.0, .description = "L_hat(0) and the centre of the prior"});
  field(v, "min", c.min, {.unit = "m", .min = 0.01, .max = 20.0, .description = "lower projection bound of L_hat"});
  field(v, "max", c.max, {.unit = "m", .min = 0.01, .max = 20.0, .description = "upper projection bound of L_hat"});
  field(v, "window", c.window,
        {.unit = "s", .min = 0.005, .max = 5.0, .description = "duration of one regression block"});
  field(v, "blocks", c.blocks,
        {.unit = "-",
         .min = 1,
         .max = static_cast<double>(CableLengthEstimator::kMaxBlocks),
         .description = "regression samples (used blocks, both axes) kept"});
  field(
      v, "outlier_fraction", c.outlier_fraction,
      {.unit = "-",
       .min = 0.01,
       .max = 100.0,
       .description = "a sample whose length differs from the samples' median by more than this fraction is left out"});
  field(v, "prior_weight", c.prior_weight,
        {.unit = "(rad/s)^2", .min = 1e-9, .max = 1e6, .description = "weight of the nominal length in the sums"});
  field(v, "min_excitation", c.min_excitation,
        {.unit = "rad/s",
         .min = 0.0,
         .max = 100.0,
         .description = "a block whose change of swing rate is below this is not used"});
}

void visit_config(config::Visitor& v, SwingScheduleParams& c) {
  using config::field;
  field(v, "cable", c.cable,
        {.unit = "m",
         .min = 0.01,
         .max = 20.0,
         .description = "cable lengths of the schedule, increasing; empty: fixed upsilon_u, gamma_u"});
  field(v, "upsilon_u", c.upsilon_u,
        {.unit = "m s/rad", .min = 0.0, .max = 1e4, .description = "Upsilon_u at each cable length (both axes)"});
  field(v, "gamma_u", c.gamma_u,
        {.unit = "m/rad", .min = -1e5, .max = 1e5, .description = "Gamma_u at each cable length (both axes)"});
  field(v, "lambda", c.lambda,
        {.unit = "1/s",
         .min = 0.0,
         .max = 1e4,
         .description = "Lambda of the x, y rows at each cable length; empty: the law's lambda"});
  field(v, "gamma_a", c.gamma_a,
        {.unit = "1/s",
         .min = 0.0,
         .max = 1e4,
         .description = "Gamma_a of the x, y rows at each cable length; empty: the law's gamma_a"});
  field(v, "estimate", c.estimate, "the online estimate of the cable length the schedule is read at");
}

void check_schedule(const SwingScheduleParams& s, const std::string& key) {
  const auto& e = s.estimate;
  if (!(e.min <= e.nominal && e.nominal <= e.max))
    throw config::RuleViolation(key + ".estimate.nominal", fmt::format("{}", e.nominal),
                                fmt::format("a length within [min, max] = [{}, {}] m", e.min, e.max));
  if (s.cable.empty() && s.upsilon_u.empty() && s.gamma_u.empty() && s.lambda.empty() && s.gamma_a.empty()) return;
  const std::size_t n = s.cable.size();
  if (n < 2)
    throw config::RuleViolation(key + ".cable", fmt::format("{} length(s)", n), "at least 2 cable lengths, or none");
  for (const auto& [name, values] : {std::pair{".upsilon_u", &s.upsilon_u}, std::pair{".gamma_u", &s.gamma_u}})
    if (values->size() != n)
      throw config::RuleViolation(key + name, fmt::format("{} number(s)", values->size()),
                                  fmt::format("{}, one per cable length", n));
  for (const auto& [name, values] : {std::pair{".lambda", &s.lambda}, std::pair{".gamma_a", &s.gamma_a}}) {
    if (!values->empty() && values->size() != n)
      throw config::RuleViolation(key + name, fmt::format("{} number(s)", values->size()),
                                  fmt::format("{}, one per cable length, or none", n));
    for (const double g : *values)
      if (!(g > 0.0))
        throw config::RuleViolation(key + name, fmt::format("[{}]", fmt::join(*values, ", ")),
                                    "gains > 0 (the law's diagonal gains are positive)");
  }
  for (std::size_t i = 1; i < n; ++i)
    if (!(s.cable[i] > s.cable[i - 1]))
      throw config::RuleViolation(key + ".cable", fmt::format("[{}]", fmt::join(s.cable, ", ")),
                                  "increasing cable lengths");
}

double schedule_at(const SwingScheduleParams& s, const std::vector<double>& values, double length) {
  const auto& c = s.cable;
  if (length <= c.front()) return values.front();
  if (length >= c.back()) return values.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(c.begin(), c.end(), length) - c.begin());
  const std::size_t lo = hi - 1;
  const double w = (length - c[lo]) / (c[hi] - c[lo]);
  return values[lo] + w * (values[hi] - values[lo]);
}

std::pair<double, double> scheduled_swing_gains(const SwingScheduleParams& s, double length) {
  return {schedule_at(s, s.upsilon_u, length), schedule_at(s, s.gamma_u, length)};
}

CableLengthEstimator::CableLengthEstimator(const CableEstimateParams& p) : p_(p) {
  if (!(p.min > 0.0 && p.min <= p.nominal && p.nominal <= p.max))
    throw std::invalid_argument("cable estimate: need 0 < min <= nominal <= max");
  if (!(p.window > 0.0 && p.blocks >= 1 && p.blocks <= static_cast<int>(kMaxBlocks) && p.outlier_fraction > 0.0 &&
        p.prior_weight > 0.0 && p.min_excitation >= 0.0))
    throw std::invalid_argument(fmt::format(
        "cable estimate: need window > 0, 1 <= blocks <= {}, outlier_fraction > 0, prior_weight > 0", kMaxBlocks));
  reset();
}

void CableLengthEstimator::reset() {
  centre_ = estimate_ = p_.nominal;
  count_ = next_ = 0;
  started_ = false;
  integral_.setZero();
  elapsed_ = 0.0;
  blocks_used_ = 0;
}

void CableLengthEstimator::assume(double length) {
  centre_ = estimate_ = std::clamp(length, p_.min, p_.max);
  count_ = next_ = 0;
}

void CableLengthEstimator::update(const Vector2d& alpha, const Vector2d& alpha_rate, const Vector3d& velocity,
                                  double dt) {
  if (!alpha.allFinite() || !alpha_rate.allFinite() || !velocity.allFinite() || !std::isfinite(dt) || dt <= 0.0) return;
  if (!started_ || dt > p_.window) {  // first sample, or a gap: a new block from here
    started_ = true;
    v_prev_ = velocity;
    rate0_ = alpha_rate;
    integral_.setZero();
    elapsed_ = 0.0;
    return;
  }
  const Vector3d dv = velocity - v_prev_;
  v_prev_ = velocity;
  for (int i = 0; i < 2; ++i)
    integral_(i) += dv(i) * std::cos(alpha(i)) + (dv(2) + math::kGravity * dt) * std::sin(alpha(i));
  elapsed_ += dt;
  if (elapsed_ >= p_.window) close_block(alpha_rate);
}

void CableLengthEstimator::close_block(const Vector2d& alpha_rate) {
  for (int i = 0; i < 2; ++i) {
    const double phi = alpha_rate(i) - rate0_(i);
    const double y = -integral_(i);
    // Huge but finite input (a rogue sample) can overflow the sums: such a block is dropped.
    if (!std::isfinite(phi * phi) || !std::isfinite(phi * y)) continue;
    if (std::abs(phi) < p_.min_excitation || std::abs(phi) < 1e-9) continue;
    samples_[next_] = {phi, y};
    next_ = (next_ + 1) % static_cast<std::size_t>(p_.blocks);
    count_ = std::min(count_ + 1, static_cast<std::size_t>(p_.blocks));
    ++blocks_used_;
  }
  solve();
  rate0_ = alpha_rate;
  integral_.setZero();
  elapsed_ = 0.0;
}

void CableLengthEstimator::solve() {
  if (count_ == 0) return;
  std::array<double, kMaxBlocks> lengths{};
  for (std::size_t j = 0; j < count_; ++j) lengths[j] = samples_[j].second / samples_[j].first;
  std::array<double, kMaxBlocks> sorted = lengths;
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(count_ / 2);
  std::nth_element(sorted.begin(), mid, sorted.begin() + static_cast<std::ptrdiff_t>(count_));
  const double median = *mid;
  double s_pp = p_.prior_weight, s_py = p_.prior_weight * centre_;
  for (std::size_t j = 0; j < count_; ++j) {
    if (std::abs(lengths[j] - median) > p_.outlier_fraction * std::abs(median)) continue;
    s_pp += samples_[j].first * samples_[j].first;
    s_py += samples_[j].first * samples_[j].second;
  }
  const double length = s_py / s_pp;
  if (std::isfinite(length)) estimate_ = std::clamp(length, p_.min, p_.max);
}

}  // namespace antiswing::control
