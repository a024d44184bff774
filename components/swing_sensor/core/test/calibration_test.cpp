// Unit tests of the pot calibration and the body-to-world step: signs, axis mapping, ranges,
// and agreement with the simulator's pot model (the convention of docs/model.md).
#include "antiswing/swing/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "antiswing/math/rotation.hpp"
#include "antiswing/simulator/sensors.hpp"

namespace antiswing::swing {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(Calibration, CentreScaleSignAndAxisMapping) {
  SwingCalibration cal;
  cal.beta_x = {.axis = 0, .centre_counts = 500.0, .counts_per_rad = 1000.0, .inverted = false};
  cal.beta_y = {.axis = 1, .centre_counts = 520.0, .counts_per_rad = 800.0, .inverted = false};
  const CountRange range;
  auto b = counts_to_body({600, 440}, cal, range);
  ASSERT_EQ(b.check, CountCheck::kOk);
  EXPECT_NEAR(b.beta.x(), 0.1, 1e-12);
  EXPECT_NEAR(b.beta.y(), -0.1, 1e-12);
  // Inverted x: the sign flips.
  cal.beta_x.inverted = true;
  b = counts_to_body({600, 440}, cal, range);
  EXPECT_NEAR(b.beta.x(), -0.1, 1e-12);
  // Swapped axes: beta_x from device axis 1, beta_y from axis 0.
  cal.beta_x = {.axis = 1, .centre_counts = 520.0, .counts_per_rad = 800.0, .inverted = false};
  cal.beta_y = {.axis = 0, .centre_counts = 500.0, .counts_per_rad = 1000.0, .inverted = false};
  b = counts_to_body({600, 440}, cal, range);
  EXPECT_NEAR(b.beta.x(), -0.1, 1e-12);
  EXPECT_NEAR(b.beta.y(), 0.1, 1e-12);
  const auto c = body_to_counts(b.beta, cal);
  EXPECT_NEAR(c[0], 600.0, 1e-9);
  EXPECT_NEAR(c[1], 440.0, 1e-9);
}

TEST(Calibration, OutOfRangeCountsAndImplausibleAnglesAreRejected) {
  SwingCalibration cal;
  CountRange range;
  range.min = {10, 10};
  range.max = {1000, 1000};
  EXPECT_EQ(counts_to_body({5, 500}, cal, range).check, CountCheck::kOutOfRange);
  EXPECT_EQ(counts_to_body({500, 1001}, cal, range).check, CountCheck::kOutOfRange);
  EXPECT_EQ(counts_to_body({11, 999}, cal, range).check, CountCheck::kOk) << "inside the limits";
  // At a limit the pot is at the end of its travel: the cable is at least that far out.
  EXPECT_EQ(counts_to_body({10, 500}, cal, range).check, CountCheck::kAtRail);
  EXPECT_EQ(counts_to_body({500, 1000}, cal, range).check, CountCheck::kAtRail);
  cal.max_angle = 20.0 * kDeg;
  EXPECT_EQ(counts_to_body({511 + 300, 511}, cal, range).check, CountCheck::kAngleTooLarge);  // ~26 deg
}

TEST(Calibration, DecodesTheSimulatorsPotCountsToItsBodyAngles) {
  sim::SwingSensorConfig sc;  // 10 bit over +-45 deg
  sc.noise_std_deg = 0.0;
  const sim::SwingSensorModel model(sc, 1);
  const SwingCalibration cal;  // the defaults describe that pot
  for (double deg : {-40.0, -12.3, 0.0, 7.7, 33.0}) {
    const int counts = model.encode(deg * kDeg);
    const auto b = counts_to_body({counts, counts}, cal, CountRange{});
    ASSERT_EQ(b.check, CountCheck::kOk);
    EXPECT_NEAR(b.beta.x(), model.decode(counts), 1e-4) << deg;
    EXPECT_NEAR(b.beta.x(), deg * kDeg, model.quantum()) << deg;
  }
}

TEST(BodyToWorld, InvertsTheSimulatorsBodyFrameAnglesForAnyAttitude) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int k = 0; k < 500; ++k) {
    Vector8d q = Vector8d::Zero();
    q[idx::kPhi] = u(rng) * 0.5;
    q[idx::kTheta] = u(rng) * 0.5;
    q[idx::kPsi] = u(rng) * 5.0;
    q[idx::kAlphaX] = u(rng);
    q[idx::kAlphaY] = u(rng);
    const Vector2d beta = sim::cable_angles_body(q);
    const Matrix3d R = math::R_WB(q[idx::kPhi], q[idx::kTheta], q[idx::kPsi]);
    const Vector2d alpha = body_to_world(beta, R);
    EXPECT_NEAR(alpha.x(), q[idx::kAlphaX], 1e-9);
    EXPECT_NEAR(alpha.y(), q[idx::kAlphaY], 1e-9);
  }
}

TEST(BodyToWorld, SignsOfASimpleTiltAndYaw) {
  // Level: alpha = beta.
  const Vector2d beta(0.1, -0.2);
  const Vector2d a0 = body_to_world(beta, Matrix3d::Identity());
  EXPECT_NEAR(a0.x(), 0.1, 1e-12);
  EXPECT_NEAR(a0.y(), -0.2, 1e-12);
  // Pitched nose-down by theta = +0.1 rad about +Y (R_WB = Ry(0.1)): a cable hanging straight
  // down in W is seen at beta_x = +0.1 in B; back in W it is vertical again.
  const Matrix3d Ry = math::R_WB(0.0, 0.1, 0.0);
  EXPECT_NEAR(body_to_world(Vector2d(0.1, 0.0), Ry).x(), 0.0, 1e-12);
  // Yawed by +90 deg: a swing toward +X_B is a swing toward +Y_W.
  const Matrix3d Rz = math::R_WB(0.0, 0.0, M_PI / 2);
  const Vector2d a = body_to_world(Vector2d(0.2, 0.0), Rz);
  EXPECT_NEAR(a.x(), 0.0, 1e-12);
  EXPECT_NEAR(a.y(), 0.2, 1e-12);
}

}  // namespace
}  // namespace antiswing::swing
