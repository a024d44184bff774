#pragma once
/// The common interface of every controller of the product (thesis law and baselines).
///
/// A controller maps the 8-DoF state (thesis eq. 2.1a: q = [x y z phi theta psi alpha_x
/// alpha_y], SI units, world frame W: X forward, Y left, Z up; Z-Y-X Euler angles) and a
/// hover set-point to a wrench: collective thrust u1 along +Z_B (N) and body torques tau_B
/// (N m). Time is an argument (dt, s); nothing reads a clock. The allocation's saturation
/// report of the previous step comes back in `SaturationFeedback` so that integrators and
/// adaptive laws stop growing while the rotors cannot deliver (anti-windup).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "antiswing/math/types.hpp"

namespace antiswing::control {

/// What the allocation could not deliver at the previous step.
struct SaturationFeedback {
  bool thrust = false;      ///< collective changed by the allocation
  bool roll_pitch = false;  ///< roll/pitch torques scaled down
  bool yaw = false;         ///< yaw torque scaled down
  [[nodiscard]] bool any() const { return thrust || roll_pitch || yaw; }
};

/// Observable internals of a controller (for control/status and the eval).
struct ControllerStatus {
  std::uint64_t steps = 0;                         ///< accepted updates
  std::uint64_t rejected_inputs = 0;               ///< updates refused for a non-finite state, set-point or dt
  bool adaptation_frozen = false;                  ///< adaptation/integration held at the last step (saturation)
  Vector3d attitude_desired = Vector3d::Zero();    ///< [phi_d theta_d psi_d] of the cascade, rad
  std::array<double, 3> kappa_hat{0.0, 0.0, 0.0};  ///< anti-swing: kappa_hat_0..2 (2.20a)
  double gamma = 0.0;                              ///< anti-swing: gamma (2.20b)
  double rho = 0.0;                                ///< anti-swing: rho (2.19)
  double r_norm = 0.0;                             ///< anti-swing: ||r|| (2.6)
  double xi_norm = 0.0;                            ///< anti-swing: ||xi||
  double gravity_estimate = 0.0;                   ///< adaptive baseline: estimate of (M_q + m_L) g, N
  double cable_length = 0.0;                       ///< anti-swing: cable length of the swing schedule, m (0: none)
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// One control step. Returns the wrench, or std::nullopt if the state, set-point or dt
  /// is not finite (or dt <= 0): then nothing changes inside and rejected_inputs counts it.
  virtual std::optional<Wrench> update(const State8& x, const Setpoint& sp, double dt,
                                       const SaturationFeedback& sat) = 0;
  /// Back to the initial adaptive gains, integrators and filters.
  virtual void reset() = 0;
  [[nodiscard]] virtual ControllerStatus status() const = 0;
  /// The setting's name ("anti_swing", "pid", ...).
  [[nodiscard]] virtual std::string name() const = 0;
};

/// True if every entry of x, sp is finite and dt is finite and > 0.
bool inputs_finite(const State8& x, const Setpoint& sp, double dt);

}  // namespace antiswing::control
