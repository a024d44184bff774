#pragma once
/// The 8-DoF plant: quadrotor with a cable-suspended payload (thesis eq. 2.1a),
///   M(q) q'' + C(q, q') q' + G(q) = Q_rotors + Q_dist,
/// q = [x y z phi theta psi alpha_x alpha_y] (m, rad), derived from the Lagrangian
/// in docs/model.md. Payload position (the alpha convention of docs/model.md):
///   p_WL = p_WB + L [sin(ax) cos(ay), sin(ay), -cos(ax) cos(ay)].
/// Rotor forces enter as [R_WB e3 u1; W^T tau_B; 0; 0] (thesis eq. 2.1b with
/// [u1 tau_B] = B omega^2 of eq. 1.1), a world force F at the payload as
/// [F; 0; J_r^T F] with J_r = d(p_WL - p_WB)/d(alpha). Rotors have first-order speed
/// dynamics toward the clamped command. Fixed-step RK4. Thesis Assumption 1 (taut
/// cable) holds by construction; the cable tension is computed each step and a step
/// in which it would be <= 0 is flagged and counted (the model stays taut).
/// No clock, no I/O: dt is an argument.
#include <cstdint>

#include "antiswing/math/types.hpp"
#include "antiswing/simulator/disturbance.hpp"
#include "antiswing/simulator/vehicle_params.hpp"

namespace antiswing::sim {

/// What happened to the inputs of one Plant::step.
struct StepReport {
  bool dt_rejected = false;            ///< dt not finite or not in (0, 0.1] s: nothing advanced
  bool command_rejected = false;       ///< a non-finite rotor command: previous command held
  int rotors_saturated = 0;            ///< rotor commands clamped to [omega_min, omega_max]
  bool disturbance_rejected = false;   ///< non-finite disturbance components replaced by 0
  bool disturbance_saturated = false;  ///< disturbance magnitude clamped to its limit
  bool state_rejected = false;         ///< step gave a non-finite/singular state: previous kept
  bool cable_slack = false;            ///< model tension <= 0 at the end of the step
  double cable_tension = 0.0;          ///< N (0 without payload)
  /// True when every input was used as given.
  bool clean() const {
    return !dt_rejected && !command_rejected && rotors_saturated == 0 && !disturbance_rejected &&
           !disturbance_saturated && !state_rejected;
  }
};

/// Running totals of StepReport flags since construction.
struct PlantCounters {
  std::uint64_t steps = 0;
  std::uint64_t dt_rejected = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t commands_saturated = 0;  ///< steps with at least one rotor clamped
  std::uint64_t disturbances_rejected = 0;
  std::uint64_t disturbances_saturated = 0;
  std::uint64_t states_rejected = 0;
  std::uint64_t slack_steps = 0;
};

class Plant {
 public:
  /// Limits applied to disturbances (magnitudes above are clamped).
  static constexpr double kMaxForce = 200.0;  ///< N
  static constexpr double kMaxTorque = 20.0;  ///< N m
  static constexpr double kMaxWind = 50.0;    ///< m/s

  /// Throws std::invalid_argument if `params.check()` fails. Starts at rest at the
  /// origin with the payload attached and the rotors at hover speed.
  explicit Plant(const VehicleParams& params);

  /// Sets the state; rotor speeds to the hover speed of the current configuration.
  void reset(const State8& s);
  /// Sets the state and the rotor speeds (rad/s, clamped to [0, omega_max]).
  void reset(const State8& s, const Vector4d& rotor_speeds);

  /// Clasp (true) / unclasp (false), consistent through the switch:
  ///  - unclasp: vehicle position, attitude and velocity continuous; the payload leaves
  ///    with its own momentum; alpha and alpha' are set to 0 and not integrated.
  ///  - clasp: the payload, at velocity v_WL0 (m/s, world; default at rest, held by a
  ///    person) directly below B, is picked up in a perfectly inelastic jerk: after the
  ///    switch it moves with the vehicle (alpha = alpha' = 0) and the linear momentum
  ///    M_q v + m_L v_WL0 is conserved.
  void set_payload_attached(bool attached, const Vector3d& v_WL0 = Vector3d::Zero());
  bool payload_attached() const { return attached_; }

  /// Advances one RK4 step of dt seconds with rotor speed commands omega_cmd (rad/s)
  /// and disturbances held over the step. Bad inputs are rejected or saturated and
  /// reported; the state stays finite.
  StepReport step(double dt, const Vector4d& omega_cmd, const Disturbance& d);

  const State8& state() const { return state_; }
  /// Rotor speeds, rad/s.
  const Vector4d& rotor_speeds() const { return rotor_; }
  /// q'' at the end of the last step (with that step's inputs), [m/s^2 ... rad/s^2].
  const Vector8d& acceleration() const { return qdd_; }
  /// Cable tension at the end of the last step, N (0 without payload).
  double cable_tension() const { return tension_; }
  /// Thrust and body torques of the current rotor speeds (thesis eq. 1.1).
  Wrench rotor_wrench() const;
  const PlantCounters& counters() const { return counters_; }
  const VehicleParams& params() const { return params_; }

  /// Total mechanical energy T + V, J (potential zero at z = 0; rotors excluded).
  double energy() const;
  /// Linear momentum of vehicle plus (attached) payload, kg m/s, world.
  Vector3d momentum() const;

  /// M(q), C(q, q') (Christoffel symbols of M), G(q) of the current configuration
  /// (payload attached or not; without payload the alpha rows are identity/zero).
  Matrix8d mass_matrix(const Vector8d& q) const;
  Matrix8d coriolis(const Vector8d& q, const Vector8d& qd) const;
  /// C(q, q') q' computed without forming C (what forward_dynamics uses).
  Vector8d coriolis_times_qd(const Vector8d& q, const Vector8d& qd) const;
  Vector8d gravity(const Vector8d& q) const;
  /// Generalised force of rotors at speeds omega (rad/s), drag and disturbance d.
  Vector8d generalized_force(const Vector8d& q, const Vector8d& qd, const Vector4d& omega, const Disturbance& d) const;
  /// q'' = M^-1 (Q - C q' - G) for state s, rotor speeds omega, disturbance d.
  Vector8d forward_dynamics(const State8& s, const Vector4d& omega, const Disturbance& d) const;

  /// Payload position and velocity, world, m and m/s. Without payload: the cable's
  /// free end, L below B.
  Vector3d p_WL() const;
  Vector3d v_WL() const;

 private:
  double payload_mass() const { return attached_ ? params_.mass_payload : 0.0; }
  double tension(const State8& s, const Vector8d& qdd, const Disturbance& d) const;
  Vector3d payload_force(const State8& s, const Disturbance& d) const;

  VehicleParams params_;
  Matrix4d effectiveness_;  // [u1 tau_B] per omega^2
  Matrix3d inertia_;        // kg m^2
  State8 state_;
  Vector4d rotor_ = Vector4d::Zero();     // rad/s
  Vector4d last_cmd_ = Vector4d::Zero();  // rad/s, last accepted command
  Vector8d qdd_ = Vector8d::Zero();
  double tension_ = 0.0;  // N
  bool attached_ = true;
  PlantCounters counters_;
};

/// Payload offset p_WL - p_WB (m) and its Jacobian J_r = d/d(alpha) (m/rad) for
/// swing angles ax, ay and cable length L.
Vector3d payload_offset(double ax, double ay, double L);
Eigen::Matrix<double, 3, 2> payload_offset_jacobian(double ax, double ay, double L);

}  // namespace antiswing::sim
