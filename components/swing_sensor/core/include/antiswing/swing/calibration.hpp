#pragma once
/// Calibration of the two-axis joystick potentiometer on the cable (thesis 3.0.1) and the
/// body-to-world step (docs/swing_sensor.md, "Calibration"; convention docs/model.md).
///
/// The pot is mounted on the vehicle: its two axes measure the cable direction in the BODY
/// frame, as angles beta = [beta_x beta_y] in the alpha convention of docs/model.md:
///   n_B = [sin(bx) cos(by), sin(by), -cos(bx) cos(by)]   (unit vector from B to the payload)
/// Each angle comes from one device axis (`axis` 0 or 1, i.e. ABS code_x / code_y or
/// SwingRaw adc_x / adc_y):
///   beta_i = sign_i * (counts[axis_i] - centre_i) / counts_per_rad_i          [rad]
/// The swing angles of q (world frame, thesis eq. 2.1a) follow with the vehicle attitude:
///   n_W = R_WB n_B,   alpha_x = atan2(n_W,x, -n_W,z),   alpha_y = asin(n_W,y)    [rad]
/// (the inverse of the simulator's pot model, antiswing::sim::cable_angles_body).
#include <array>
#include <cstdint>
#include <optional>

#include "antiswing/config/schema.hpp"
#include "antiswing/math/types.hpp"

namespace antiswing::swing {

/// One angle of the pot.
struct AxisCalibration {
  std::int64_t axis = 0;           ///< device axis giving this angle: 0 (x / adc_x) or 1 (y / adc_y)
  double centre_counts = 511.5;    ///< counts at beta = 0 (cable along -Z_B)
  double counts_per_rad = 366.34;  ///< counts per rad (10-bit ADC over +-80 deg: 1023 / (160 deg in rad))
  bool inverted = false;           ///< true: counts grow toward negative beta
};
void visit_config(config::Visitor& v, AxisCalibration& c);

/// Both angles and the accepted count range of each device axis.
struct SwingCalibration {
  AxisCalibration beta_x{.axis = 0};
  AxisCalibration beta_y{.axis = 1};
  /// Largest plausible |beta| (body frame), rad: a reading beyond it is out of range.
  double max_angle = 1.3963;  // rad (80 deg: the simulated pot's travel)
};
void visit_config(config::Visitor& v, SwingCalibration& c);

/// Inclusive count range of each device axis [min, max] (from EVIOCGABS or config).
struct CountRange {
  std::array<std::int64_t, 2> min{0, 0};
  std::array<std::int64_t, 2> max{1023, 1023};
};

enum class CountCheck : std::uint8_t { kOk = 0, kOutOfRange = 1, kAngleTooLarge = 2, kAtRail = 3 };

/// Body-frame angles of a reading, or why it is rejected: a count outside `range`
/// (kOutOfRange: the pot is disconnected or shorted, or the range is wrong), a count equal to
/// either end of `range` (kAtRail: the pot is at the end of its travel, so the cable is at
/// least that far out and the reading is a bound, not a measurement; a pot whose wiper lost
/// contact reads there too) or |beta| > max_angle (kAngleTooLarge).
struct BodyAngles {
  CountCheck check = CountCheck::kOk;
  Vector2d beta = Vector2d::Zero();  ///< rad, body frame (valid when check == kOk)
};
BodyAngles counts_to_body(const std::array<std::int64_t, 2>& counts, const SwingCalibration& cal,
                          const CountRange& range);

/// Unit cable direction in B of body angles beta (rad).
Vector3d cable_direction(const Vector2d& beta);
/// Swing angles alpha (world frame, docs/model.md) of body angles beta under attitude R_WB.
Vector2d body_to_world(const Vector2d& beta, const Matrix3d& R_WB);
/// Counts of body angles beta (the inverse of counts_to_body without rounding; tests, writers).
std::array<double, 2> body_to_counts(const Vector2d& beta, const SwingCalibration& cal);

}  // namespace antiswing::swing
