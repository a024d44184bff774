#pragma once
/// Reconstruction of the adaptive controller the thesis compares against ("[50]"; our guess:
/// S. Yang and B. Xian, "Energy-based nonlinear adaptive control design for the quadrotor
/// UAV system with a suspended payload", IEEE TIE 67(3), 2020). Known from the thesis: the
/// citation, that it is adaptive and has no measure against state-dependent uncertainty,
/// and that its gains were "selected as in [50]". The structure below is a reconstruction
/// typical of that family (composite-error adaptive slung-load control), not the published
/// law, whose text was not available (docs/controller.md):
///   composite (energy-coupled) error   eta   = e_p + lambda_s L_hat s(alpha),
///                                      s(alpha) = [sin ax cos ay, sin ay, 0]
///   (the horizontal payload offset; lambda_s = 1 makes eta the payload position error),
///   eta' from the analytic derivative of s(alpha),
///   force law                          F_W = -Kp eta - Kd eta' + theta_hat e3,
///   adaptive gravity term (estimate of (M_q + m_L) g, N):
///                                      theta_hat' = -k_theta (eta'_z + c_theta eta_z),
///   projected onto [theta_min, theta_max], no growth while the mixer saturates,
///   no state-dependent uncertainty bound (the point of the thesis's comparison),
///   inner loop: F_W -> u1, phi_d, theta_d (cascade.hpp), then attitude_pd.hpp.
#include "antiswing/control/attitude_pd.hpp"
#include "antiswing/control/cascade.hpp"
#include "antiswing/control/controller.hpp"

namespace antiswing::control {

struct AdaptiveBaselineParams {
  std::array<double, 3> kp{3.0, 3.0, 8.0};  ///< N/m
  std::array<double, 3> kd{3.0, 3.0, 5.0};  ///< N s/m
  double lambda_s = 0.0;                    ///< swing coupling weight, -
  double cable_length = 0.6;                ///< L_hat, m
  double theta_hat0 = 15.0;                 ///< initial estimate of (M_q + m_L) g, N
  double k_theta = 4.0;                     ///< adaptation gain, N/m
  double c_theta = 1.0;                     ///< 1/s
  double theta_min = 0.0;                   ///< N
  double theta_max = 40.0;                  ///< N
  CascadeParams cascade;
  AttitudePdParams attitude;
};
void visit_config(config::Visitor& v, AdaptiveBaselineParams& c);

class AdaptiveBaselineController final : public Controller {
 public:
  explicit AdaptiveBaselineController(const AdaptiveBaselineParams& p);
  std::optional<Wrench> update(const State8& x, const Setpoint& sp, double dt, const SaturationFeedback& sat) override;
  void reset() override;
  [[nodiscard]] ControllerStatus status() const override { return status_; }
  [[nodiscard]] std::string name() const override { return "adaptive_baseline"; }

 private:
  AdaptiveBaselineParams p_;
  double theta_hat_ = 0.0;  // N
  ControllerStatus status_;
};

}  // namespace antiswing::control
