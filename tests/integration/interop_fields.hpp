#pragma once
// Field lists of every IDL type (same order as in idl/*.idl), shared by the Fast DDS and
// the Cyclone DDS interop processes. Each process expands them with its own accessor
// (Fast DDS: m.name(), Cyclone: m.name), fills every field with a distinct deterministic
// value and, on the reading side, compares every field exactly.
//
// A type added to idl/ must be added here: interop_test checks the count against the
// topic table.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <type_traits>

// clang-format off
#define AS_FIELDS_MocapPose(F) F(timestamp_sample) F(timestamp) F(frame_number) F(rigid_body_id) F(p_WB) F(q_WB) F(mean_marker_error) F(tracking_valid)
#define AS_FIELDS_ImuSample(F) F(timestamp_sample) F(timestamp) F(gyro_B) F(accel_B) F(valid)
#define AS_FIELDS_SwingRaw(F) F(timestamp_sample) F(timestamp) F(adc_x) F(adc_y)
#define AS_FIELDS_SwingState(F) F(timestamp_sample) F(timestamp) F(alpha_x) F(alpha_y) F(alpha_x_rate) F(alpha_y_rate) F(valid)
#define AS_FIELDS_VehicleState(F) F(timestamp_sample) F(timestamp) F(q) F(qd) F(pose_valid) F(swing_valid) F(valid) F(q_std) F(qd_std)
#define AS_FIELDS_Setpoint(F) F(timestamp_sample) F(timestamp) F(p_WB) F(psi)
#define AS_FIELDS_ControlWrench(F) F(timestamp_sample) F(timestamp) F(u1) F(tau_B) F(controller_id)
#define AS_FIELDS_ControllerStatus(F) F(timestamp_sample) F(timestamp) F(rho) F(kappa_hat) F(gamma) F(r_norm) F(xi_norm) F(cable_length) F(saturated) F(rejected_inputs) F(mode) F(stale) F(controller_id)
#define AS_FIELDS_MotorCommand(F) F(timestamp_sample) F(timestamp) F(omega) F(armed)
#define AS_FIELDS_SafetyStatus(F) F(timestamp_sample) F(timestamp) F(state) F(previous_state) F(violated_rules) F(cause_rules) F(worst_rule) F(worst_value) F(worst_limit) F(transitions) F(non_finite_samples) F(reason)
#define AS_FIELDS_ComponentStatus(F) F(timestamp_sample) F(timestamp) F(name) F(rate_hz) F(period_mean_s) F(period_max_s) F(period_jitter_s) F(iterations) F(overruns) F(rejected_inputs) F(health)
#define AS_FIELDS_SimCommand(F) F(timestamp_sample) F(timestamp) F(command_id) F(kind) F(force_W) F(duration_s) F(wind_W)
#define AS_FIELDS_SimGroundTruth(F) F(timestamp_sample) F(timestamp) F(q) F(qd) F(omega) F(payload_attached)
#define AS_FIELDS_AllocationStatus(F) F(timestamp_sample) F(timestamp) F(limit) F(unallocated) F(saturated)
#define AS_FIELDS_ArmingCommand(F) F(timestamp_sample) F(timestamp) F(command_id) F(kind) F(source)
#define AS_FIELDS_MixerStatus(F) F(timestamp_sample) F(timestamp) F(state) F(previous_state) F(transitions) F(refusals) F(reason)
#define AS_FIELDS_MocapStatus(F) F(timestamp_sample) F(timestamp) F(state) F(natnet_major) F(natnet_minor) F(multicast) F(rigid_body_id) F(frames_received) F(poses_published) F(decode_errors) F(out_of_order) F(frames_missed) F(body_missing) F(untracked) F(rejected) F(stale_episodes) F(latency_s) F(frame_age_s) F(diagnosis)

// T(Type, topic constant)
#define AS_INTEROP_TYPES(T) \
  T(MocapPose, kMocapPose) T(ImuSample, kImu) T(SwingRaw, kSwingRaw) T(SwingState, kSwing) \
  T(VehicleState, kVehicleState) T(Setpoint, kSetpoint) T(ControlWrench, kControlWrench) \
  T(ControllerStatus, kControlStatus) T(MotorCommand, kMotors) T(SafetyStatus, kSafetyStatus) \
  T(ComponentStatus, kComponentStatus) T(SimCommand, kSimCommand) T(SimGroundTruth, kSimGroundTruth) \
  T(AllocationStatus, kAllocation) T(ArmingCommand, kArming) T(MixerStatus, kMixerStatus) \
  T(MocapStatus, kMocapStatus)
// clang-format on

namespace antiswing::interop {

inline constexpr std::size_t kTypeCount = 17;

/// Deterministic distinct values: the k-th scalar of a message (k counts over all fields and
/// array elements). Integers use their full width (large uint64, negative int32); doubles
/// are negative and positive, fractional, of very different magnitudes.
class Values {
 public:
  explicit Values(std::uint32_t seed) : k_(seed * 1000u) {}

  template <class V>
  V next() {
    const std::uint64_t k = ++k_;
    if constexpr (std::is_same_v<V, bool>) {
      return (k % 2) == 1;
    } else if constexpr (std::is_same_v<V, char>) {
      return static_cast<char>('a' + k % 26);
    } else if constexpr (std::is_floating_point_v<V>) {
      const double sign = (k % 2) ? -1.0 : 1.0;
      double scale = 1.0;
      for (std::uint64_t i = 0; i < k % 9; ++i) scale *= 10.0;
      return static_cast<V>(sign * (static_cast<double>(k) + 0.1234567890123) * scale * 1e-4);
    } else if constexpr (std::is_same_v<V, std::uint64_t>) {
      return 0xF000000000000000ULL + k * 0x0123456789ABULL;
    } else if constexpr (std::is_signed_v<V>) {
      return static_cast<V>(-static_cast<std::int64_t>(k * 100003 % 2000000000));
    } else {
      return static_cast<V>(0xFFFFFFFFu - k * 7919u);  // wraps for narrow types, still distinct per field
    }
  }

 private:
  std::uint64_t k_;
};

/// Fills one field (scalar, std::array, C array; char arrays get NUL-terminated text).
class Filler {
 public:
  explicit Filler(std::uint32_t seed) : values_(seed) {}

  template <class V>
  void scalar(V& v) {
    v = values_.template next<V>();
  }
  template <class V>
  void array(V* data, std::size_t n) {
    if constexpr (std::is_same_v<V, char>) {
      for (std::size_t i = 0; i < n; ++i) data[i] = '\0';
      for (std::size_t i = 0; i + 1 < n && i < 12; ++i) data[i] = values_.template next<char>();
    } else {
      for (std::size_t i = 0; i < n; ++i) data[i] = values_.template next<V>();
    }
  }
  template <class V>
  void operator()(const char* /*name*/, V& v) {
    if constexpr (std::is_array_v<V>) {
      array(&v[0], std::extent_v<V>);
    } else if constexpr (requires {
                           v.data();
                           v.size();
                         }) {
      array(v.data(), v.size());
    } else {
      scalar(v);
    }
  }

 private:
  Values values_;
};

/// Compares one field of a received message with the expected one (exact, bitwise for doubles).
class Checker {
 public:
  explicit Checker(std::uint32_t seed) : filler_(seed) {}

  template <class V>
  void operator()(const char* name, const V& got) {
    V expected{};
    filler_(name, expected);
    // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bitwise on purpose (doubles, no padding)
    if (std::memcmp(&expected, &got, sizeof(V)) != 0) {
      ok_ = false;
      if (!first_bad_.empty()) return;
      first_bad_ = name;
    }
  }
  bool ok() const { return ok_; }
  const std::string& first_bad() const { return first_bad_; }

 private:
  Filler filler_;
  bool ok_ = true;
  std::string first_bad_;
};

}  // namespace antiswing::interop
