#pragma once
/// The thesis's three figures (position error, attitude error, swing angles over time) and
/// the safety state over a flight, from a recording alone: decodes vehicle/state, setpoint
/// and safety/status CDR with the IDL schema stored in the MCAP file.
///
/// Errors as in `antiswing eval`'s traces: e_p = p_WB - p_WB,d (m), phi and theta (deg),
/// psi - psi_d (deg), alpha_x and alpha_y (deg); t = timestamp_sample of vehicle/state, s,
/// from the first one. The set-point in force is the newest setpoint received (log time)
/// before the state; before any set-point, the first one recorded.
#include <string>
#include <vector>

#include "antiswing/recording/mcap.hpp"

namespace antiswing::recording {

struct FlightRow {
  double t;       // s
  double e_p[3];  // m
  double phi_deg, theta_deg, psi_err_deg;
  double alpha_x_deg, alpha_y_deg;
};

struct SafetyRow {
  double t;   // s, same time base as FlightRow
  int state;  // SAFETY_NOMINAL 0 .. SAFETY_KILL 3
  std::string reason;
};

struct FlightTrace {
  std::vector<FlightRow> rows;
  std::vector<SafetyRow> safety;
  bool had_setpoint = false;
  std::size_t undecodable = 0;  // messages of the three topics that did not decode (skipped)
};

/// Throws McapError if the recording has no vehicle/state channel or messages.
FlightTrace extract_flight_trace(const McapContents& file);

/// "t,ex,ey,ez,phi_deg,theta_deg,psi_err_deg,alpha_x_deg,alpha_y_deg" CSV (header + rows).
std::string flight_csv(const FlightTrace& trace);
/// "t,state" CSV, a step per change (the state holds until the next row), last row at t_end.
std::string safety_csv(const FlightTrace& trace);
/// gnuplot script drawing position_error.png, attitude_error.png, swing_angles.png and
/// safety_state.png from flight.csv and safety.csv in its directory (`have_safety` false:
/// the safety figure says that the recording has no safety/status).
std::string flight_gnuplot_script(const std::string& title, bool have_safety);

}  // namespace antiswing::recording
