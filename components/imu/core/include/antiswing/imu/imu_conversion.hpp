#pragma once
/// From IIO raw counts to SI in the body frame (docs/imu.md, "Conversion"):
///   value_S = (raw + offset) * scale     (IIO ABI: in_anglvel_* in rad/s, in_accel_* in m/s^2)
///   gyro_B = R_BS gyro_S,  accel_B = R_BS accel_S
/// R_BS is a signed permutation given per body axis as the sensor axis it reads
/// ("+x", "-y", ...): body_x = "+y" means X_B = +Y_S. Only proper rotations (det +1) are
/// accepted: a mirror image is a configuration error.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "antiswing/math/types.hpp"

namespace antiswing::imu {

/// The allowed axis names.
const std::vector<std::string>& axis_names();

/// R_BS from the sensor axis of each body axis; nullopt if an axis is unknown, repeated, or
/// the result is not a proper rotation.
std::optional<Matrix3d> axis_map(const std::array<std::string, 3>& body_from_sensor);

/// scale and offset of one channel (sysfs _scale, _offset).
struct ChannelScale {
  double scale = 1.0;   ///< SI unit per count
  double offset = 0.0;  ///< counts added before scaling
};

/// Scales of the six channels: gyro x y z, accel x y z (sensor axes).
struct ImuScales {
  std::array<ChannelScale, 3> anglvel;
  std::array<ChannelScale, 3> accel;
};

struct ImuSi {
  Vector3d gyro_B = Vector3d::Zero();   ///< rad/s
  Vector3d accel_B = Vector3d::Zero();  ///< m/s^2 (specific force)
};

/// Converts raw counts to SI in B.
ImuSi convert(const std::array<std::int64_t, 3>& anglvel_raw, const std::array<std::int64_t, 3>& accel_raw,
              const ImuScales& scales, const Matrix3d& R_BS);

}  // namespace antiswing::imu
