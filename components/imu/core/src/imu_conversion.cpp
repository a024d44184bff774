#include "antiswing/imu/imu_conversion.hpp"

#include <Eigen/LU>

namespace antiswing::imu {

const std::vector<std::string>& axis_names() {
  static const std::vector<std::string> k{"+x", "-x", "+y", "-y", "+z", "-z"};
  return k;
}

std::optional<Matrix3d> axis_map(const std::array<std::string, 3>& body_from_sensor) {
  Matrix3d R = Matrix3d::Zero();
  std::array<bool, 3> used{false, false, false};
  for (int row = 0; row < 3; ++row) {
    const std::string& a = body_from_sensor[static_cast<std::size_t>(row)];
    if (a.size() != 2 || (a[0] != '+' && a[0] != '-') || a[1] < 'x' || a[1] > 'z') return std::nullopt;
    const int col = a[1] - 'x';
    if (used[static_cast<std::size_t>(col)]) return std::nullopt;
    used[static_cast<std::size_t>(col)] = true;
    R(row, col) = a[0] == '+' ? 1.0 : -1.0;
  }
  if (R.determinant() < 0.5) return std::nullopt;
  return R;
}

ImuSi convert(const std::array<std::int64_t, 3>& anglvel_raw, const std::array<std::int64_t, 3>& accel_raw,
              const ImuScales& scales, const Matrix3d& R_BS) {
  Vector3d g, a;
  for (std::size_t i = 0; i < 3; ++i) {
    g[static_cast<int>(i)] = (static_cast<double>(anglvel_raw[i]) + scales.anglvel[i].offset) * scales.anglvel[i].scale;
    a[static_cast<int>(i)] = (static_cast<double>(accel_raw[i]) + scales.accel[i].offset) * scales.accel[i].scale;
  }
  return {R_BS * g, R_BS * a};
}

}  // namespace antiswing::imu
