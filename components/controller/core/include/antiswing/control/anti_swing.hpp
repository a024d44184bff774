#pragma once
/// The adaptive anti-swing law of the thesis (chapter 2), one class for the three settings
/// anti_swing_thesis, anti_swing and anti_swing_no_gamma (they differ only in config).
///
/// Signals (q_a = [x y z phi theta psi], q_u = [alpha_x alpha_y]):
///   e_a  = q_a - q_a^d, q_a^d = [x^d y^d z^d phi^d theta^d psi^d]   (after 2.5; psi error wrapped)
///   e_a' = q_a'                                     (thesis: q_a^d treated as constant)
///   u    = s_u q_u, u' = s_u q_u'  with s_u = swing_sign * swing_scale (1 and 1 in the thesis)
///   r    = Ya e_a' + Ga e_a + Yu u' + Gu u                                    (2.6)
///   S_r  = Ga e_a' + Gu u'                                                    (after 2.7)
///   xi   = [e_a; q_u; e_a'; q_u'],  chi = [q_u; q_u']        (after 2.11 and 2.17, rad, SI)
///   rho  = (kh_0 + kh_1 ||xi|| + kh_2 ||xi||^2 + gamma) / (1 - E)             (2.19)
///   Dtau = rho r / sqrt(||r||^2 + eps)                                      (Remark 3)
///   v    = -Lambda r - S_r - Dtau                                             (2.8)
///   tau  = b_hat^-1 v                     (b_hat_reading = "inverse", thesis verbatim)
///   tau  = diag(b_hat) Ya^-1 v            (b_hat_reading = "nominal_inertia", see below)
///   tau_p += m_ff g e3                    (gravity feed-forward, m_ff = 0 in the thesis)
///   kh_i' = (||r|| + ||chi||) ||xi||^i - kh_i beta ||chi|| ||xi||^i            (2.20a)
///   gamma' = -gamma (1 + gamma_1 ||xi||^4) + nu                               (2.20b)
/// Ya, Ga, Lambda, b_hat diagonal 6x6; Yu, Gu 6x2 with only (x, alpha_x) and (y, alpha_y)
/// non-zero (thesis 3.0.2).
///
/// "nominal_inertia" reading: b = (Ya - Yu Muu^-1 Mau^T) Ms^-1 (2.7) is ~Ya Ms^-1, so its
/// nominal is b_hat = Ya M_hat^-1 and tau = b_hat^-1 v = M_hat Ya^-1 v, where M_hat =
/// diag(b_hat values of 3.0.2) = nominal mass/inertia (kg, kg m^2). Then (2.9) holds in SI
/// units when M_hat ~ Ms; the verbatim b_hat^-1 of 3.0.2 cannot satisfy (2.9) (b ~ 100 for
/// the attitude rows).
///
/// Cascade (underactuated vehicle, thesis silent; docs/controller.md): tau_p (3 rows) is a
/// desired world force; force_to_attitude() gives u1 and phi^d, theta^d, which become the
/// roll/pitch entries of q_a^d. Evaluated in two passes per step: pass 1 with the previous
/// phi^d, theta^d gives tau_p and the new phi^d, theta^d; pass 2 evaluates the law with
/// them; its tau is the output. tau_q (generalised Euler-angle torques) -> tau_B = W^-T tau_q
/// (W = euler_rate_to_body_rate).
///
/// Integration of (2.20) with dt, signals frozen over the step (both laws are linear in
/// their own state): x_{k+1} = x_inf + (x_k - x_inf) exp(-a dt), x_inf = c / a, with
/// a = 1 + gamma_1 ||xi||^4, c = nu for gamma and a = beta ||chi|| ||xi||^i,
/// c = (||r|| + ||chi||) ||xi||^i for kh_i (a = 0: x += c dt). Hence gamma in (0, max(gamma_0,
/// nu)] and kh_i >= 0 for any dt and any ||xi||. Anti-windup: while the allocation reports
/// saturation the gains may decrease but not grow. kh_i is clamped to kappa_max (a documented
/// safety limit, not part of the thesis). use_gamma = false holds gamma at 0 (the ablation).
///
/// Departures from the printed law (docs/controller.md, "Robust-adaptive modifications"),
/// all off by default (so the defaults and anti_swing_thesis.yaml are the printed law):
///   sigma-modification of (2.20a), eq. (2.20a'):
///     kh_i' = (||r||_dz + ||chi||) ||xi||^i - kh_i (beta ||chi|| ||xi||^i + sigma)
///     with ||r||_dz = max(0, ||r|| - r_dead_zone) (a dead zone on ||r||); kh_i projected
///     onto [0, kappa_max]. With sigma > 0 kh_i decays when the swing is zero.
///   adaptive gravity term, eq. (2.8'):  tau_z += m_hat g, m_hat(0) = gravity_ff_mass (the
///     NOMINAL mass, a config value), m_hat' = -k_m g r_z - sigma_m (m_hat - m_nom),
///     projected onto [mass_min, mass_max], no growth of |m_hat - m_nom| while saturated.
///   bounded robust gain, eq. (2.19'): rho = min(rho of (2.19), rho_max) when rho_max > 0, so
///     ||Delta_tau|| <= rho_max whatever kh_i and ||xi|| (the kh_2 ||xi||^2 term is otherwise
///     a gain that grows with the error: behind a loop delay it is a high-gain loop).
///   robust_adaptive = false: Delta_tau = 0 and no adaptation (the anti_swing_linear ablation).
///   Gamma_u of either sign (2.6'): the printed law has Gamma_u = 2.5 Upsilon_u > 0; a negative
///     Gamma_u is allowed (config range), phase lead of the swing terms (docs/controller.md).
///   swing_schedule (2.6'''): Upsilon_u and Gamma_u (and, with the table's lambda, gamma_a
///     columns, the x, y entries of Lambda and Gamma_a) read from a table over the cable length
///     at the online estimate of cable_estimate.hpp (the fixed gains when the table is empty). Reason: the linear margins (docs/eval.md) show that no fixed pair damps the
///     swing on both a 0.3 m and a 1.2 m cable; the estimate is projected onto its bounds, so the
///     gains stay inside the table's range whatever the input.
///   attitude_loop = inner_pd (eq. 2.8''): the law's translational rows (x, y, z of r, S_r,
///     Delta_tau, v, with the swing terms and the adaptation) are the outer loop; the cascade
///     turns tau_p into u1 and phi^d, theta^d, and the attitude is tracked by the inner
///     attitude PD of attitude_pd.hpp (the baselines' inner loop) instead of the attitude rows
///     of (2.6)-(2.8). The attitude rows of r, S_r and Delta_tau are zero, so ||r||, rho and
///     the adaptation see the translational error only; xi and chi are as printed. Reason:
///     with b_hat = 0.02 > J the attitude rows cannot be both fast and robust to delay, and an
///     attitude loop well above the swing frequency is what lets the position rows damp the
///     swing (docs/controller.md). attitude_loop = thesis_rows (default) is the printed law.
#include <string>

#include "antiswing/config/schema.hpp"
#include "antiswing/control/attitude_pd.hpp"
#include "antiswing/control/cable_estimate.hpp"
#include "antiswing/control/cascade.hpp"
#include "antiswing/control/controller.hpp"

namespace antiswing::control {

/// Gains listed in thesis 3.0.2 that no equation of chapter 2 uses; kept so that the
/// thesis configuration is verbatim. Not read by the law.
struct UnusedThesisGains {
  std::array<double, 3> eta{2.0, 3.0, 1.0};
  std::array<double, 3> zeta{1.0, 2.0, 1.0};
  double gamma_0 = 2.0;
  double gamma_2 = 2.0;
};
void visit_config(config::Visitor& v, UnusedThesisGains& c);

/// How b_hat is read (see above): "inverse" or "nominal_inertia" in the file.
enum class AttitudeLoop { kThesisRows, kInnerPd };
inline constexpr std::array<config::EnumName<AttitudeLoop>, 2> kAttitudeLoopNames{
    {{AttitudeLoop::kThesisRows, "thesis_rows"}, {AttitudeLoop::kInnerPd, "inner_pd"}}};

enum class BHatReading { kInverse, kNominalInertia };
inline constexpr std::array<config::EnumName<BHatReading>, 2> kBHatReadingNames{
    {{BHatReading::kInverse, "inverse"}, {BHatReading::kNominalInertia, "nominal_inertia"}}};

struct AntiSwingParams {
  std::array<double, 6> upsilon_a{1, 1, 3, 2, 2, 2};             ///< Ya, diag, s (rate weight of r)
  std::array<double, 6> gamma_a{1, 1, 2, 4, 4, 4};               ///< Ga, diag
  std::array<double, 2> upsilon_u{0.02, 0.02};                   ///< Yu(x, alpha_x), Yu(y, alpha_y)
  std::array<double, 2> gamma_u{0.05, 0.05};                     ///< Gu = 2.5 Yu (thesis 3.0.2); < 0: (2.6')
  std::array<double, 6> lambda{1.0, 1.0, 1.2, 0.5, 0.5, 0.2};    ///< Lambda, diag, 1/s
  std::array<double, 6> b_hat{1.5, 1.5, 1.5, 0.02, 0.02, 0.04};  ///< b_hat values of 3.0.2
  BHatReading b_hat_reading = BHatReading::kInverse;             ///< inverse (verbatim) or nominal_inertia
  double E = 0.3;                                                ///< (2.9) bound, < 1
  double beta = 3.0;                                             ///< (2.20a) leakage gain
  double gamma_1 = 1.0;                                          ///< (2.20b)
  double nu = 0.001;                                             ///< (2.20b)
  double eps = 0.1;                                              ///< Remark 3 smoothing
  std::array<double, 3> kappa_hat0{0.01, 0.01, 0.01};            ///< kh_i(0)
  double gamma0 = 0.1;                                           ///< gamma(0)
  bool use_gamma = true;                                         ///< false: gamma held at 0 (thesis ablation)
  double swing_scale = 1.0;          ///< s_u magnitude: 1 = swing in rad in r, 57.2958 = in deg
  double swing_sign = 1.0;           ///< +1 or -1: sign convention of alpha in r
  double gravity_ff_mass = 0.0;      ///< m_ff: nominal (M_q + m_L) of the feed-forward, kg (0 = none)
  double kappa_max = 1000.0;         ///< safety clamp of kh_i
  double rho_max = 0.0;              ///< bound of rho (2.19'), so |Delta_tau| <= rho_max; 0 = none (printed law)
  bool freeze_on_saturation = true;  ///< anti-windup of (2.20)
  double sigma = 0.0;                ///< sigma-modification leakage of kh_i, 1/s (2.20a'); 0 = printed law
  double r_dead_zone = 0.0;          ///< dead zone on ||r|| in (2.20a'), units of r; 0 = none
  double mass_adapt_gain = 0.0;      ///< k_m of (2.8'), kg/(m^2/s); 0 = fixed feed-forward
  double mass_leak = 0.0;            ///< sigma_m of (2.8'): leakage of m_hat toward m_nom, 1/s
  double mass_min = 0.0;             ///< projection bounds of m_hat, kg
  double mass_max = 5.0;             ///< kg
  bool robust_adaptive = true;       ///< false: Delta_tau = 0, no adaptation (anti_swing_linear)
  AttitudeLoop attitude_loop = AttitudeLoop::kThesisRows;  ///< inner_pd: (2.8'') outer loop over attitude
  AttitudePdParams attitude;                               ///< the inner loop of attitude_loop = inner_pd
  SwingScheduleParams swing_schedule;  ///< (2.6'''): swing (and lateral) gains read at the estimated cable length
  CascadeParams cascade;
  UnusedThesisGains unused;
};
void visit_config(config::Visitor& v, AntiSwingParams& c);

/// Internals of one evaluation of the law (exposed for tests).
struct AntiSwingTerms {
  Vector6d e_a, ed_a, r, S_r, delta_tau, v, tau;
  Eigen::Matrix<double, 16, 1> xi;  ///< [e_a; q_u; e_a'; q_u']
  Vector4d chi;
  double rho = 0.0;
};

class AntiSwingController final : public Controller {
 public:
  /// @throws std::invalid_argument on E >= 1, a non-positive diagonal gain or |swing_sign| != 1.
  AntiSwingController(std::string name, const AntiSwingParams& p);

  std::optional<Wrench> update(const State8& x, const Setpoint& sp, double dt, const SaturationFeedback& sat) override;
  void reset() override;
  [[nodiscard]] ControllerStatus status() const override { return status_; }
  [[nodiscard]] std::string name() const override { return name_; }

  /// Evaluates (2.6), (2.19), Remark 3 and (2.8) with the current adaptive gains for a given
  /// q_a^d (no state change). tau is the generalised force before the cascade, including the
  /// gravity feed-forward on the z row.
  [[nodiscard]] AntiSwingTerms evaluate(const State8& x, const Vector6d& qa_desired) const;

  /// Exact step of (2.20) over dt for frozen signals (static for tests).
  static double gamma_step(double gamma, double xi_norm, double gamma_1, double nu, double dt);
  static double kappa_step(double kappa, int i, double r_norm, double chi_norm, double xi_norm, double beta, double dt,
                           double sigma = 0.0);

  [[nodiscard]] const std::array<double, 3>& kappa_hat() const { return kappa_hat_; }
  [[nodiscard]] double gamma() const { return gamma_; }
  /// m_hat of (2.8'), kg.
  [[nodiscard]] double mass_estimate() const { return m_hat_; }
  /// The cable length the swing schedule is read at, m (the nominal one without a schedule).
  [[nodiscard]] double cable_length_estimate() const { return cable_.estimate(); }
  /// Holds the schedule at `length` (a converged estimate: tests, the linear margins).
  void assume_cable_length(double length);
  /// The swing gains in use (fixed, or scheduled) of the x and y rows.
  [[nodiscard]] const std::array<double, 2>& upsilon_u() const { return upsilon_u_; }
  [[nodiscard]] const std::array<double, 2>& gamma_u() const { return gamma_u_; }
  /// Lambda and Gamma_a in use (the x, y entries fixed, or scheduled).
  [[nodiscard]] const Vector6d& lambda() const { return Lambda_; }
  [[nodiscard]] const Vector6d& gamma_a() const { return Ga_; }

 private:
  std::string name_;
  AntiSwingParams p_;
  Vector6d Ya_, Ga_, Lambda_, gain_;  // gain_: the diagonal map v -> tau; Ga_, Lambda_ in use (x, y scheduled)
  std::array<double, 3> kappa_hat_{};
  double gamma_ = 0.0;
  double m_hat_ = 0.0;                  // kg, gravity term of (2.8')
  double phi_d_ = 0.0, theta_d_ = 0.0;  // rad, cascade output of the last step
  CableLengthEstimator cable_;
  std::array<double, 2> upsilon_u_{}, gamma_u_{};  // in use: fixed, or scheduled on cable_
  ControllerStatus status_;

  void apply_schedule();
  [[nodiscard]] bool scheduled() const { return !p_.swing_schedule.cable.empty(); }
  [[nodiscard]] double cable_length_status() const { return scheduled() ? cable_.estimate() : 0.0; }
};

}  // namespace antiswing::control
