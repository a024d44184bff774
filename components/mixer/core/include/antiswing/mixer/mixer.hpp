#pragma once
/// Quad-X control allocation with rotor limits and sequential desaturation.
///
/// Effectiveness (thesis eq. 1.1, generalised in antiswing/math/rotor_geometry.hpp):
///   w = [u1 tau_x tau_y tau_z]^T = B * s,   s_i = omega_i^2  ((rad/s)^2)
/// The unconstrained allocation is s = B^-1 w. Rotor limits are s_i in [omega_min^2, omega_max^2].
///
/// Sequential desaturation (the PX4 ControlAllocationSequentialDesaturation idea, airmode
/// for roll/pitch; re-derived here for a 4x4 invertible B):
///   1. s_rp = B^-1 [0 tau_x tau_y 0]. If its spread max(s_rp) - min(s_rp) exceeds the range
///      omega_max^2 - omega_min^2, roll/pitch are scaled by k_rp = range / spread (< 1),
///      otherwise k_rp = 1: roll/pitch are kept whenever any collective can hold them.
///   2. Collective: c = u1 / (4 C_T) per rotor is shifted into the interval that keeps
///      k_rp s_rp + c inside the limits (airmode: thrust is raised or lowered to keep
///      roll/pitch; the change is reported as a thrust reduction/increase).
///   3. Yaw last: s_y = B^-1 [0 0 0 tau_z] scaled by the largest k_y in [0, 1] that keeps
///      every rotor inside the limits (yaw only gets the remaining headroom).
/// The achieved wrench is B s; the difference to the request is reported so that a
/// controller can stop integrating/adapting (anti-windup).
#include <array>
#include <cstdint>

#include "antiswing/math/rotor_geometry.hpp"
#include "antiswing/math/types.hpp"

namespace antiswing::mixer {

/// Rotor geometry and limits of the vehicle (SI units).
struct MixerParams {
  math::RotorGeometry geometry;
  double omega_min = 100.0;   ///< idle rotor speed when armed, rad/s
  double omega_max = 1000.0;  ///< maximum rotor speed, rad/s
};

/// Axis order of the per-axis report (as AllocationStatus, idl/allocation_status.idl).
enum Axis : int { kRoll = 0, kPitch = 1, kYaw = 2, kThrust = 3 };

/// Per-axis limit sign: what an axis hit (AllocationStatus.limit: ALLOC_FREE/UPPER/LOWER).
enum class AxisLimit : std::int8_t {
  kFree = 0,   ///< delivered as requested
  kUpper = 1,  ///< achieved < requested: the axis wanted more than the rotors could give
  kLower = -1  ///< achieved > requested: the axis wanted less than the rotors could give
};

/// What the allocation did to the request.
struct Saturation {
  bool thrust_changed = false;      ///< collective shifted away from the requested u1
  bool roll_pitch_reduced = false;  ///< tau_x, tau_y scaled by roll_pitch_scale < 1
  bool yaw_reduced = false;         ///< tau_z scaled by yaw_scale < 1
  double roll_pitch_scale = 1.0;    ///< in [0, 1]
  double yaw_scale = 1.0;           ///< in [0, 1]
  double thrust_delta = 0.0;        ///< achieved u1 - requested u1, N
  /// Per axis [roll pitch yaw thrust]: the sign of (requested - achieved), kFree within
  /// 1e-9 max(1, |requested|).
  std::array<AxisLimit, 4> limit{AxisLimit::kFree, AxisLimit::kFree, AxisLimit::kFree, AxisLimit::kFree};
  /// requested - achieved per axis [roll pitch yaw thrust], [N m, N m, N m, N].
  Vector4d unallocated = Vector4d::Zero();
  /// True if any axis was not delivered as requested.
  [[nodiscard]] bool any() const { return thrust_changed || roll_pitch_reduced || yaw_reduced; }
};

/// One allocation.
struct Allocation {
  Vector4d omega_sq = Vector4d::Zero();  ///< rotor speeds squared, (rad/s)^2
  Vector4d omega = Vector4d::Zero();     ///< rotor speeds, rad/s
  Wrench requested;                      ///< the input
  Wrench achieved;                       ///< B * omega_sq
  Saturation saturation;
};

/// Counters of the allocator.
struct MixerStatus {
  std::uint64_t allocations = 0;      ///< accepted requests
  std::uint64_t rejected_inputs = 0;  ///< requests with NaN/inf, ignored
  std::uint64_t saturated = 0;        ///< accepted requests with any saturation
};

/// The allocator. Holds the last valid allocation so that a rejected request repeats it.
class Mixer {
 public:
  /// @throws std::invalid_argument if B is singular or the limits are not 0 <= min < max.
  explicit Mixer(const MixerParams& params);

  /// Allocates `w`. A request with a non-finite entry is rejected: the previous allocation
  /// (initially all rotors at omega_min) is returned unchanged and rejected_inputs counts it.
  /// @return the allocation; `accepted` (if given) says whether `w` was used.
  const Allocation& allocate(const Wrench& w, bool* accepted = nullptr);

  [[nodiscard]] const Matrix4d& effectiveness() const { return B_; }
  [[nodiscard]] const MixerParams& params() const { return params_; }
  [[nodiscard]] const MixerStatus& status() const { return status_; }
  [[nodiscard]] const Allocation& last() const { return last_; }

  /// Largest collective thrust, N (all rotors at omega_max).
  [[nodiscard]] double max_thrust() const;

 private:
  MixerParams params_;
  Matrix4d B_;
  Matrix4d B_inv_;
  double s_min_ = 0.0;  // (rad/s)^2
  double s_max_ = 0.0;  // (rad/s)^2
  Allocation last_;
  MixerStatus status_;
};

}  // namespace antiswing::mixer
