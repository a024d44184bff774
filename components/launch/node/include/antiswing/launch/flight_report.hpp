#pragma once
/// The figures of one launched flight, from its recording alone (the MCAP file that
/// `antiswing launch --record` writes): `antiswing launch` prints them at the end of a run,
/// `antiswing-launch report RUN.mcap` prints them for any recording, and the end-to-end tests
/// check them. Decodes the CDR of sim/ground_truth (the true plant state; vehicle/state, the
/// estimate, when the recording has no ground truth, e.g. on the vehicle), actuators/status
/// and safety/status with the IDL schemas stored in the file.
///
/// Time: t = 0 at the mixer's first ARMED transition (the simulator releases the vehicle from
/// its stand hold at the first armed motor command, so the scenario's clock starts there too);
/// the flight is [0, the mixer leaving ARMED or the end of the recording]. Errors as in
/// `antiswing eval`: e_p = p_WB - p_ref (m), phi, theta, psi - psi_ref (deg), alpha_x, alpha_y
/// (deg, thesis eq. 2.1a q[6], q[7]).
#include <limits>
#include <string>
#include <vector>

#include "antiswing/recording/mcap.hpp"

namespace antiswing::launch {

struct FlightReportOptions {
  double p_ref_W[3] = {0.0, 0.0, 1.0};  ///< hover set-point, m (the scenario's setpoint.p_WB)
  double psi_ref = 0.0;                 ///< rad
  double push_t_s = -1.0;               ///< scenario time of the push, s; < 0: no push
  double push_duration_s = 0.0;         ///< s
  double swing_limit_deg = 2.0;         ///< "damped": the swing's deviation from equilibrium stays below this, deg
  double hover_tolerance_m = 0.1;       ///< "hover reached": |e_p| below this, m
};

struct SafetyEvent {
  double t_s;  ///< flight time, s (negative: before arming)
  int state;   ///< SAFETY_*
  std::string reason;
};

struct FlightReport {
  std::string source;          ///< "sim/ground_truth" or "vehicle/state"
  bool armed = false;          ///< the mixer reported ARMED
  double flight_s = 0.0;       ///< length of the armed flight, s
  std::size_t samples = 0;     ///< state samples in the flight
  double rms_p_m[3] = {};      ///< RMS position error per axis, m
  double rms_att_deg[3] = {};  ///< RMS phi, theta, psi - psi_ref, deg
  double rms_swing_deg[2] = {};
  /// max |e_p| from 0.5 s after arming to the push (or the end), m: hover held before the push.
  double hover_max_error_m = std::numeric_limits<double>::quiet_NaN();
  /// first flight time with |e_p| < hover_tolerance_m, s (NaN: never).
  double hover_reached_s = std::numeric_limits<double>::quiet_NaN();
  double peak_swing_deg = 0.0;  ///< max sqrt(alpha_x^2 + alpha_y^2) after the push, deg
  /// time from the end of the push until the swing's deviation from its equilibrium (the mean
  /// swing over the 1 s before the push: in a wind the payload hangs off the vertical) stays
  /// below swing_limit_deg to the end of the flight, s (NaN: not damped by the end; 0 if it
  /// never exceeded it). The same definition as `antiswing eval`'s settling time.
  double swing_damped_s = std::numeric_limits<double>::quiet_NaN();
  int mixer_final_state = -1;       ///< last MIXER_* recorded, -1: none
  int worst_safety_state = -1;      ///< worst SAFETY_* during the flight, -1: none
  std::vector<SafetyEvent> safety;  ///< safety state changes (the whole recording)
};

/// Throws recording::McapError if the recording has neither sim/ground_truth nor vehicle/state.
FlightReport flight_report(const recording::McapContents& file, const FlightReportOptions& opt);

/// The flight's RMS table and checks as text, e.g.
///   flight: 18.0 s armed, 4500 samples of sim/ground_truth
///   RMS     x 1.2 cm  y 2.0 cm  z 0.4 cm | phi 0.8 theta 0.7 psi 0.1 deg | alpha_x 1.1 alpha_y 1.3 deg
///   ...
std::string format_report(const FlightReport& r, const FlightReportOptions& opt);

}  // namespace antiswing::launch
