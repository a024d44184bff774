#pragma once
/// What one closed-loop flight is judged by: the divergence rules and the metrics of the
/// eval (RMS errors, settling after the push, residual swing, effort), accumulated step by
/// step from the true state, independent of how the flight is run (graph_flight.hpp).
#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "antiswing/math/types.hpp"
#include "antiswing/simulator/scenario.hpp"

namespace antiswing::tools {

/// Settling threshold of the swing norm, deg.
inline constexpr double kSettleDeg = 2.0;

struct Metrics {
  bool diverged = false;
  double t_diverged = std::numeric_limits<double>::quiet_NaN();  ///< s
  std::string divergence_reason;
  std::array<double, 3> rms_pos{};        ///< m
  std::array<double, 3> rms_att_deg{};    ///< deg
  std::array<double, 2> rms_swing_deg{};  ///< deg
  /// Time after the last disturbance ends (push, body_push, gust, clasp or unclasp:
  /// last_disturbance_end) until ||alpha - alpha_ref|| stays below 2 deg, s, where
  /// alpha_ref is the mean swing over the 1 s before the first disturbance (the equilibrium the
  /// wind holds the payload at, ~1.7 deg in hover_push_wind); NaN if the swing does not
  /// stay below for at least the last 1 s of the run (or there is no disturbance).
  double settling_time = std::numeric_limits<double>::quiet_NaN();
  bool settled = false;
  double peak_swing_deg = 0.0;  ///< max ||alpha|| from the first disturbance on, deg
  /// RMS of ||alpha - alpha_ref|| from the end of the first disturbance to the end, deg: how
  /// well the swing is damped after it (alpha_ref as for settling_time).
  double residual_swing_deg = 0.0;
  double effort = 0.0;    ///< RMS rotor-speed deviation from hover, rad/s
  double duration = 0.0;  ///< simulated s
  std::uint64_t rejected_states = 0;
  std::uint64_t saturated_steps = 0;
};

/// End of the last push event of the scenario, s (NaN if none).
double push_end(const sim::Scenario& scenario);

/// True for the timeline events that count as a disturbance for settling: push, body_push,
/// gust, clasp, unclasp (not the steady wind).
bool is_disturbance(const sim::TimelineEvent& e);
/// End of the last disturbance (push, body_push and gust: t + duration; clasp and unclasp:
/// t), s (NaN if none). The settling time is measured from here.
double last_disturbance_end(const sim::Scenario& scenario);
/// Start of the first disturbance, s (NaN if none): the swing reference is the mean over
/// the 1 s before it.
double first_disturbance_start(const sim::Scenario& scenario);

/// Why the flight counts as diverged at state `x` (non-finite state, tilt or swing beyond
/// 90 deg, ground contact z < 0), or an empty string if it has not.
std::string divergence_reason(const State8& x);

/// The errors of one true state against the set-point.
struct Errors {
  Vector3d e_p = Vector3d::Zero();    ///< p_WB - p_sp, m, world
  Vector3d att = Vector3d::Zero();    ///< phi, theta, wrap(psi - psi_sp), rad
  Vector2d swing = Vector2d::Zero();  ///< alpha_x, alpha_y, rad
};
Errors errors(const State8& x, const Setpoint& sp);

/// The wind floor of a payload: the swing (alpha_x, alpha_y) the air alone gives a payload of
/// mass `payload_mass` on a cable of `cable_length` hung from a point held still, with its swing
/// critically damped. Each step takes the payload's equilibrium in the instantaneous air
/// velocity w (at rest, its drag k |w| w beside its weight: equilibrium()) through a critically
/// damped pendulum at sqrt(g / L). A controller that holds the vehicle still cannot keep the
/// swing nearer to its mean than this; one can only by letting the vehicle go with the air.
class WindFloor {
 public:
  /// `drag_quad` is the payload's quadratic drag coefficient (N s^2/m^2, VehicleParams'
  /// drag_quad_payload). @throws std::invalid_argument unless mass and cable > 0, drag >= 0.
  WindFloor(double payload_mass, double cable_length, double drag_quad);
  /// Advances the filter by dt (s) with the air velocity `wind_W` (m/s, world) and returns its
  /// swing, rad. The first call starts it at rest at that equilibrium.
  Vector2d step(double dt, const Vector3d& wind_W);
  /// The swing at which the cable of a payload at rest in air velocity `wind_W` hangs (its
  /// tension balances weight and drag), rad, in the plant's convention (payload offset
  /// L (sin ax cos ay, sin ay, -cos ax cos ay)).
  [[nodiscard]] Vector2d equilibrium(const Vector3d& wind_W) const;

 private:
  double mass_, omega_, drag_;
  bool started_ = false;
  Vector2d y_ = Vector2d::Zero(), yd_ = Vector2d::Zero();
};

/// Accumulates the Metrics of one flight from the true state after every simulation step.
class MetricsAccumulator {
 public:
  /// `omega_hover`: the hover rotor speeds the effort is measured from, rad/s.
  MetricsAccumulator(const sim::Scenario& scenario, const Vector4d& omega_hover);
  /// One simulation step at time t (s): errors `e` of the true state, rotor speeds (rad/s).
  void add(double t, const Errors& e, const Vector4d& rotor_speeds);
  /// The flight diverged at t (s) for `reason` (no further add()).
  void diverge(double t, const std::string& reason);
  /// The metrics of the flight, which ended at `duration` (s).
  [[nodiscard]] Metrics finish(double duration, std::uint64_t rejected_states, std::uint64_t saturated_steps) const;

 private:
  Metrics m_;
  Vector4d omega_hover_;                     // rad/s
  double t_push_end_;                        // end of the last disturbance (last_disturbance_end), s
  double t_push_start_;                      // start of the first disturbance, s
  double t_first_end_;                       // end of the first push, s
  std::array<double, 3> s_pos_{}, s_att_{};  // sums of squares, m^2, rad^2
  std::array<double, 2> s_sw_{};             // rad^2
  double s_eff_ = 0.0;                       // (rad/s)^2
  double s_res_ = 0.0;                       // deg^2
  double last_above_ = -1.0;                 // last time the swing deviation exceeded kSettleDeg, s
  std::uint64_t n_ = 0, n_ref_ = 0, n_res_ = 0;
  Vector2d ref_sum_ = Vector2d::Zero(), swing_ref_ = Vector2d::Zero();  // rad
};

}  // namespace antiswing::tools
