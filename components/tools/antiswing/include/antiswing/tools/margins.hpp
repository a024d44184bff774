#pragma once
/// Linear stability margins of an anti_swing setting over the corners of an envelope
/// (`antiswing margins`, docs/eval.md "Linear margins").
///
/// The law's linear part (anti_swing_linear: robust term and adaptation off; attitude_loop =
/// inner_pd) is linearised at hover from the controller's own code (AntiSwingController::
/// evaluate, force_to_attitude, attitude_pd, by central differences), closed around a linear
/// plant at the control rate, and judged by the largest growth rate of the closed loop,
/// ln|z| / T over its eigenvalues z (1/s; < 0: every mode decays). Three decoupled loops at hover:
///   lateral (x with pitch, y with roll): (M + m) x'' + m L alpha'' - (M + m) g a = 0,
///     x'' + L alpha'' + g alpha = 0 (the cable's pendulum; no payload: no alpha), J a'' = tau;
///   vertical: (M + m) z'' = u1;  yaw: J_zz psi'' = tau_psi;
/// each torque or thrust behind the first-order rotor lag, the law's inputs late by their
/// latency (the estimator refers its state to the newest IMU sample, so position, velocity and
/// attitude are as late as the IMU; the swing as the pot), its output late by the command path.
/// Delays are whole control periods (rounded). The plant's drag, the rotor saturation and the
/// estimator's filtering are not modelled: a growing corner is a finding, a decaying one is no
/// proof that the nonlinear flight holds.
#include <cstdint>
#include <string>
#include <vector>

#include "antiswing/control/anti_swing.hpp"
#include "antiswing/tools/envelope.hpp"

namespace antiswing::tools {

/// One lateral axis of the linearised law: F = -kp e - kd e' + k_swing alpha + k_swing_rate alpha'
/// (N), tilt set-point a_d = tilt_per_newton F (rad), torque = torque_kp (a_d - a) - torque_kd a'.
struct LateralLaw {
  double kp = 0.0;               ///< N/m
  double kd = 0.0;               ///< N s/m
  double k_swing = 0.0;          ///< N/rad
  double k_swing_rate = 0.0;     ///< N s/rad
  double tilt_per_newton = 0.0;  ///< rad/N
  double torque_kp = 0.0;        ///< N m/rad
  double torque_kd = 0.0;        ///< N m s/rad
};

/// A single-axis loop: u = -kp e - kd e' (N or N m).
struct AxisLaw {
  double kp = 0.0;
  double kd = 0.0;
};

struct LinearisedAntiSwing {
  LateralLaw x, y;  ///< y: in the frame a = -phi, in which it reads as x does
  AxisLaw z, yaw;
};

/// @throws std::invalid_argument unless p.attitude_loop is inner_pd.
/// With a swing schedule (2.6''') the law is linearised with its cable-length estimate held at
/// `cable_length` (a converged estimate; > 0), else at the schedule's nominal length.
LinearisedAntiSwing linearise(const control::AntiSwingParams& p, double cable_length = 0.0);

/// Plant and timing of one corner.
struct LoopPoint {
  double rate_hz = 250.0;
  double vehicle_mass = 1.5;     ///< kg
  double payload_mass = 0.0;     ///< kg, 0: no payload (no swing)
  double cable_length = 0.6;     ///< m
  double inertia = 0.0125;       ///< kg m^2 about the loop's axis
  double rotor_tau = 0.03;       ///< s
  double state_latency = 0.0;    ///< s: position, velocity, attitude, rates
  double swing_latency = 0.0;    ///< s
  double command_latency = 0.0;  ///< s, the whole command path
};

struct Growth {
  double rate = 0.0;       ///< largest ln|z| / T, 1/s
  double frequency = 0.0;  ///< arg z / T of that eigenvalue, rad/s
  /// Lateral loops in envelope_margins' rows: lateral_swing_share of that mode (0 otherwise).
  double swing_share = 0.0;
};

Growth lateral_growth(const LateralLaw& law, const LoopPoint& p);

/// How much of the lateral loop's slowest mode (the eigenvalue of largest modulus) the swing
/// carries: |L alpha| / (|x| + |L alpha|) of its eigenvector, the payload's motion about the
/// vehicle against the vehicle's own (1: the swing alone, 0: the position alone; 0 without a
/// payload).
double lateral_swing_share(const LateralLaw& law, const LoopPoint& p);

/// Horizon of lateral_push_settling, s.
inline constexpr double kPushSettlingHorizon = 12.0;

/// The envelope's settling metric on the linear lateral loop of lateral_growth: the loop started
/// by a push on the payload (a swing rate alone, also in the delayed samples the law reads),
/// scaled so that the swing peaks at `peak_deg`; returns the time until |alpha| stays below
/// 2 deg, s (kPushSettlingHorizon if it never does within it).
/// @throws std::invalid_argument without a payload or with peak_deg <= 2.
double lateral_push_settling(const LateralLaw& law, const LoopPoint& p, double peak_deg);
/// mass (vertical, kg) or inertia (yaw, kg m^2) in p.vehicle_mass + p.payload_mass or p.inertia:
/// `moment` is the plant's mass or inertia.
Growth axis_growth(const AxisLaw& law, double moment, const LoopPoint& p);

struct MarginRow {
  std::string loop;  ///< lateral x, lateral y, vertical, yaw
  int corners = 0;
  int growing = 0;                     ///< corners with growth > 0
  Growth worst;                        ///< over all corners
  LoopPoint worst_point;               ///< where
  std::vector<double> worst_by_rate;   ///< per rates_hz entry, 1/s
  std::vector<double> worst_by_cable;  ///< lateral loops: per cable of MarginRow::cables, payload attached, 1/s
  std::vector<double> share_by_cable;  ///< lateral loops: lateral_swing_share of each cable's worst corner
};

struct MarginOptions {
  int hops = 0;          ///< control periods added to the command path (the graph's hops)
  int cable_points = 4;  ///< cable lengths from the range's start to its end
};

/// Every loop over the corners of `env`'s ranges around `nominal`: payload none, at its
/// minimum and maximum; cable_points cables; every other range at both ends; every rate.
std::vector<MarginRow> envelope_margins(const LinearisedAntiSwing& law, const EnvelopeConfig& env,
                                        const sim::VehicleParams& nominal, const MarginOptions& opt);
/// The same for a law that depends on the cable (a swing schedule): `per_cable[i]` is the law
/// linearised at margin_cables(env, opt)[i]; the vertical and yaw loops are the first one's. A
/// lateral corner without a payload is flown with every one of the laws (the estimate holds
/// where the last swing left it) and counts once, at the worst of them.
/// @throws std::invalid_argument unless there is one law per cable.
std::vector<MarginRow> envelope_margins(const std::vector<LinearisedAntiSwing>& per_cable, const EnvelopeConfig& env,
                                        const sim::VehicleParams& nominal, const MarginOptions& opt);

/// The cable lengths of envelope_margins: opt.cable_points from the range's start to its end.
std::vector<double> margin_cables(const EnvelopeConfig& env, const MarginOptions& opt);

/// The four gains of one cable's lateral rows (x and y alike): Lambda and Gamma_a of the x, y
/// rows, Gamma_u, Upsilon_u (the swing_schedule columns of eq. 2.6''').
struct LateralRow {
  double lambda = 0.0;     ///< 1/s
  double gamma_a = 0.0;    ///< -
  double gamma_u = 0.0;    ///< m/rad
  double upsilon_u = 0.0;  ///< m s/rad
};

/// `antiswing schedule-search`: one cable's lateral row for the swing's linear settling.
struct RowSearchOptions {
  double cable = 0.6;          ///< m
  double kp_min = 0.0;         ///< N/m: floor of the row's position stiffness (LateralLaw::kp)
  int plants = 24;             ///< drawn from the tuning envelope's ranges at this cable
  std::uint64_t rng_seed = 1;  ///< the plants' draws and the search's
  double peak_deg = 40.0;      ///< the push's swing peak (lateral_push_settling)
  double corner_decay = 0.05;  ///< every corner must decay faster than this, 1/s
  int budget = 450;            ///< cost evaluations (CMA-ES with restarts)
};

struct RowSearchResult {
  LateralRow start, best;
  double start_cost = 0.0, best_cost = 0.0;
  double mean_settling = 0.0;     ///< s, over the drawn plants (best row)
  double nominal_settling = 0.0;  ///< s, the worst of the nominal plants (best row)
  double corner_growth = 0.0;     ///< 1/s, the worst corner (best row)
  double start_mean_settling = 0.0, start_nominal_settling = 0.0, start_corner_growth = 0.0;
  int evaluations = 0;
};

/// The row at `opt.cable` that minimises mean + 0.5 worst-nominal lateral_push_settling, the mean
/// over `opt.plants` plants drawn from `tuning`'s ranges (payload, vehicle mass and inertia, rotor
/// lag, IMU, swing and command latency, extra periods, rate), the nominal plants `nominal`'s
/// (payload at its minimum, middle and maximum, the ranges' starts for the rest, every rate),
/// subject to every corner of `corners`' ranges at its lowest rate (envelope_margins at this
/// cable) decaying faster than opt.corner_decay and to kp >= opt.kp_min (penalties). Starts from
/// p's row at the cable (its schedule read there, else its fixed x gains). The law is linearised
/// by linearise(), so the gains are the controller's own. Deterministic for a seed.
RowSearchResult search_lateral_row(const control::AntiSwingParams& p, const EnvelopeConfig& tuning,
                                   const EnvelopeConfig& nominal, const EnvelopeConfig& corners,
                                   const sim::VehicleParams& vehicle, const RowSearchOptions& opt);

/// p with the fixed lateral gains of `row` (x and y) and no swing schedule.
control::AntiSwingParams with_lateral_row(const control::AntiSwingParams& p, const LateralRow& row);

/// Markdown tables of the rows (by rate; the lateral loops by cable).
std::string margins_table(const std::vector<MarginRow>& rows, const std::vector<double>& rates_hz,
                          const std::vector<double>& cables);

}  // namespace antiswing::tools
