#pragma once
/// Swing angle and rate filter (docs/swing_sensor.md, "Filter"): per axis an independent
/// 2-state Kalman filter on x = [alpha, alpha'] with a constant-rate model driven by white
/// angular acceleration of power spectral density q (rad^2/s^3), measuring alpha with white
/// noise of variance r (rad^2). For a measurement z at time t (dt = t - t_prev, s):
///   predict  x = F x,  P = F P F^T + Q,   F = [1 dt; 0 1],  Q = q [dt^3/3 dt^2/2; dt^2/2 dt]
///   update   S = P00 + r,  K = P[:,0] / S,  x += K (z - x0),  P = (I - K H) P,  H = [1 0]
/// The first measurement (and the first after a gap longer than max_gap) initialises
/// x = [z, 0], P = diag(r, rate0^2). Time is an argument (ns); nothing is read from a clock.
/// This is the optimal linear estimator for that model: with the 200 Hz pot (0.1 deg noise,
/// 0.088 deg quantum) its rate is about nine times closer to the truth than a finite
/// difference (test SwingFilter.RateBeatsFiniteDifferences).
#include <cstdint>
#include <optional>

#include "antiswing/config/schema.hpp"
#include "antiswing/math/types.hpp"

namespace antiswing::swing {

struct SwingFilterConfig {
  double accel_psd = 0.5;           ///< q: PSD of the white angular acceleration, rad^2/s^3
  double measurement_std = 0.0022;  ///< sqrt(r): angle noise incl. quantisation, rad (0.125 deg)
  double initial_rate_std = 1.0;    ///< rate std at initialisation, rad/s
  double max_gap_s = 0.1;           ///< a larger gap between measurements re-initialises, s
};
void visit_config(config::Visitor& v, SwingFilterConfig& c);

/// Filtered swing of both axes.
struct SwingEstimate {
  std::int64_t t_ns = 0;                  ///< time of the last measurement, ns
  Vector2d alpha = Vector2d::Zero();      ///< rad
  Vector2d rate = Vector2d::Zero();       ///< rad/s
  Vector2d alpha_std = Vector2d::Zero();  ///< sqrt(P00) per axis, rad
  Vector2d rate_std = Vector2d::Zero();   ///< sqrt(P11) per axis, rad/s
};

class SwingFilter {
 public:
  /// @throws std::invalid_argument unless q > 0, r > 0, rate0 > 0, max_gap > 0 (all finite).
  explicit SwingFilter(const SwingFilterConfig& c);

  /// Fuses measurement `alpha` (rad) taken at t_ns. Returns false (and changes nothing) for a
  /// non-finite measurement or t_ns <= the previous measurement time.
  bool update(std::int64_t t_ns, const Vector2d& alpha);
  /// Forgets the state: the next measurement initialises.
  void reset() { initialised_ = false; }
  [[nodiscard]] bool initialised() const { return initialised_; }
  /// The estimate at the last measurement. Precondition: initialised().
  [[nodiscard]] SwingEstimate estimate() const;
  /// Number of re-initialisations after a gap (not counting the first).
  [[nodiscard]] std::uint64_t gap_resets() const { return gap_resets_; }

 private:
  void init(std::int64_t t_ns, const Vector2d& z);
  SwingFilterConfig c_;
  bool initialised_ = false;
  std::int64_t t_ns_ = 0;           // ns
  Vector2d x0_ = Vector2d::Zero();  // rad
  Vector2d x1_ = Vector2d::Zero();  // rad/s
  Vector2d p00_ = Vector2d::Zero(), p01_ = Vector2d::Zero(), p11_ = Vector2d::Zero();
  std::uint64_t gap_resets_ = 0;
};

}  // namespace antiswing::swing
