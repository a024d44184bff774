#pragma once
/// Thrust-to-pulse curve of an ESC + rotor (PX4 THR_MDL_FAC style), and its inverse.
///
/// With the normalised thrust of one rotor T = f / f_max = (omega / omega_max)^2 in [0, 1]
/// and the normalised command u = (pulse - pwm_min_us) / (pwm_max_us - pwm_min_us) in [0, 1],
/// the ESC + rotor is modelled as
///   T = a u^2 + (1 - a) u,        a = thrust_model_factor in [0, 1]
/// (a = 0: thrust linear in the pulse; a = 1: thrust quadratic, i.e. rotor speed linear in
/// the pulse). The mixer inverts it:
///   u = T                                          (a = 0)
///   u = (-(1 - a) + sqrt((1 - a)^2 + 4 a T)) / (2 a)  (a > 0)
/// Stopped rotors (disarmed, killed) get pwm_disarmed_us, below pwm_min_us, which an ESC
/// reads as "off". Keys live in the vehicle file (config/vehicle/q450.yaml, section `esc`).
#include <cstdint>

#include "antiswing/config/schema.hpp"

namespace antiswing::pwm {

struct EscCurve {
  double pwm_min_us = 1000.0;        ///< pulse for u = 0 (armed, zero thrust), us
  double pwm_max_us = 2000.0;        ///< pulse for u = 1 (full thrust, omega_max), us
  double pwm_disarmed_us = 900.0;    ///< pulse of a stopped rotor (disarmed, killed), us
  double thrust_model_factor = 0.3;  ///< a of T = a u^2 + (1 - a) u, PX4 THR_MDL_FAC, 1
  /// Throws std::invalid_argument unless 0 < disarmed < min < max and a in [0, 1].
  void check() const;
};
void visit_config(config::Visitor& v, EscCurve& c);

/// Pulse width (us) for the normalised thrust t in [0, 1] (clamped; NaN -> disarmed pulse).
double pulse_us(const EscCurve& c, double t);
/// Normalised thrust in [0, 1] for a pulse width (us, clamped to [min, max]).
/// A pulse below pwm_min_us is a stopped rotor: see is_stop_pulse().
double thrust_fraction(const EscCurve& c, double pulse_us);
/// True for a pulse an ESC reads as "off": below the midpoint of pwm_disarmed_us and
/// pwm_min_us (so that both values are unambiguous whatever the timer resolution).
bool is_stop_pulse(const EscCurve& c, double pulse_us);

}  // namespace antiswing::pwm
