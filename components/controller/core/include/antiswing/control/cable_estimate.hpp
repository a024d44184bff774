#pragma once
/// Online estimate of the cable length L from the swing and the vehicle's velocity, and the
/// schedule of the swing gains Upsilon_u, Gamma_u (optionally the lateral rows' Lambda,
/// Gamma_a) on it (eq. 2.6''' of docs/controller.md; a
/// product addition, not in the thesis, which does not give L either).
///
/// The pendulum's tangential equation (cable at the centre of mass, rigid, massless; the
/// payload's position x_L = x + L sin(alpha_x) in the XZ plane, docs/model.md) is
///   L alpha_x'' = -(x'' cos alpha_x + (z'' + g) sin alpha_x)
/// whatever the controller does (the vehicle's acceleration is measured, not modelled), and
/// the same for alpha_y with y''. Integrated over a block of duration T it needs no second
/// derivative of anything:
///   L (alpha'(t1) - alpha'(t0)) = -sum_k (dv_x,k cos alpha_k + (dv_z,k + g dt_k) sin alpha_k)
///                 phi (rad/s)  =  y (m/s)
/// with dv the change of the estimated velocity over one sample. Each block (and axis) with
/// |phi| at least min_excitation is one regression sample of L phi = y; the last `blocks` of
/// them are kept. A push on the payload (a person's hand, the thesis's experiment) is a force
/// the equation does not have: the blocks it spans say another length. So the estimate is the
/// least-squares one over the kept samples whose own length y/phi lies within outlier_fraction
/// of their median, with a prior at the nominal length:
///   L_hat = (w0 L_nom + sum phi_j y_j) / (w0 + sum phi_j^2),  j kept and not outliers,
/// projected onto [min, max]. Only used blocks enter, so the estimate holds while the swing is
/// quiet (no excitation, no drift). Axis cross terms are second order in the angles and are
/// neglected; the payload's drag is a small force of the same kind (a bias of ~1 %).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "antiswing/config/schema.hpp"
#include "antiswing/math/types.hpp"

namespace antiswing::control {

struct CableEstimateParams {
  double nominal = 0.6;            ///< m: L_hat(0) and the prior's centre
  double min = 0.2;                ///< m: projection bounds of L_hat
  double max = 2.0;                ///< m
  double window = 0.25;            ///< s: duration of one regression block
  int blocks = 12;                 ///< samples (used blocks, both axes) kept
  double outlier_fraction = 0.25;  ///< a sample whose y/phi is further than this from the median is left out
  double prior_weight = 0.05;      ///< (rad/s)^2: weight w0 of the nominal length
  double min_excitation = 0.3;     ///< rad/s: a block with |phi| below this is not used
};
void visit_config(config::Visitor& v, CableEstimateParams& c);

class CableLengthEstimator {
 public:
  static constexpr std::size_t kMaxBlocks = 64;  ///< the largest `blocks`

  /// @throws std::invalid_argument on an inconsistent parameter set.
  explicit CableLengthEstimator(const CableEstimateParams& p);

  /// One sample: swing angles [alpha_x alpha_y] (rad), their rates (rad/s), the world
  /// velocity of the vehicle (m/s) and the time since the previous sample (s). A gap longer
  /// than one window drops the block in progress. Non-finite input is ignored.
  void update(const Vector2d& alpha, const Vector2d& alpha_rate, const Vector3d& velocity, double dt);
  void reset();
  /// Holds `length` (projected) as the estimate and the prior's centre, data forgotten (tests and
  /// the linear margins: a converged estimate). reset() goes back to the nominal length.
  void assume(double length);

  [[nodiscard]] double estimate() const { return estimate_; }
  [[nodiscard]] std::uint64_t blocks_used() const { return blocks_used_; }

 private:
  void close_block(const Vector2d& alpha_rate);
  void solve();

  CableEstimateParams p_;
  double estimate_ = 0.0;
  double centre_ = 0.0;                                          // the prior's centre: nominal, or the assumed length
  std::array<std::pair<double, double>, kMaxBlocks> samples_{};  // (phi, y), a ring
  std::size_t count_ = 0, next_ = 0;
  bool started_ = false;
  Vector3d v_prev_ = Vector3d::Zero();
  Vector2d rate0_ = Vector2d::Zero();  // alpha' at the block's start
  Vector2d integral_ = Vector2d::Zero();
  double elapsed_ = 0.0;
  std::uint64_t blocks_used_ = 0;
};

/// Upsilon_u, Gamma_u (and, when given, the lateral rows' Lambda and Gamma_a) as
/// piecewise-linear functions of the cable length (clamped at the table's ends). Empty `cable`:
/// no schedule (the fixed gains of the law). Empty `lambda` / `gamma_a`: the law's own x, y
/// entries at every length.
struct SwingScheduleParams {
  std::vector<double> cable;      ///< m, strictly increasing, >= 2 points (or empty)
  std::vector<double> upsilon_u;  ///< m s/rad, one per cable point
  std::vector<double> gamma_u;    ///< m/rad, one per cable point
  std::vector<double> lambda;     ///< 1/s, Lambda of the x, y rows: one per cable point, or empty
  std::vector<double> gamma_a;    ///< 1/s, Gamma_a of the x, y rows: one per cable point, or empty
  CableEstimateParams estimate;
};
void visit_config(config::Visitor& v, SwingScheduleParams& c);

/// @throws config::RuleViolation (a std::invalid_argument) naming `key`'s sub-key unless the
/// table is empty or well formed and the estimate's nominal lies within its bounds.
void check_schedule(const SwingScheduleParams& s, const std::string& key = "swing_schedule");

/// The scheduled (upsilon_u, gamma_u) at length L (s.cable not empty).
std::pair<double, double> scheduled_swing_gains(const SwingScheduleParams& s, double length);

/// One column of the table (one value per s.cable point) read at length L, clamped at the ends.
double schedule_at(const SwingScheduleParams& s, const std::vector<double>& values, double length);

}  // namespace antiswing::control
