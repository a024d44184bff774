#include <cmath>

#include <gtest/gtest.h>

#include "antiswing/control/cascade.hpp"
#include "antiswing/math/rotation.hpp"

namespace antiswing::control {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(Cascade, UpwardForceGivesLevelAttitude) {
  const CascadeOutput c = force_to_attitude(Vector3d(0, 0, 16.7), 0.7, Matrix3d::Identity(), CascadeParams{});
  EXPECT_NEAR(c.phi_d, 0.0, 1e-12);
  EXPECT_NEAR(c.theta_d, 0.0, 1e-12);
  EXPECT_NEAR(c.u1, 16.7, 1e-12);
}

TEST(Cascade, TiltedForceGivesTheAnglesAndThrust) {
  // F forward (+X_W) at 10 deg from vertical, yaw 0: pitch +10 deg (nose down moves +X).
  const double T = 17.0;
  const Vector3d F(T * std::sin(10 * kDeg), 0.0, T * std::cos(10 * kDeg));
  CascadeOutput c = force_to_attitude(F, 0.0, Matrix3d::Identity(), CascadeParams{});
  EXPECT_NEAR(c.theta_d, 10 * kDeg, 1e-12);
  EXPECT_NEAR(c.phi_d, 0.0, 1e-12);
  EXPECT_NEAR(c.u1, T * std::cos(10 * kDeg), 1e-12);  // body_z projection at level attitude
  CascadeParams norm;
  norm.thrust_projection = ThrustProjection::kNorm;
  EXPECT_NEAR(force_to_attitude(F, 0.0, Matrix3d::Identity(), norm).u1, T, 1e-12);
  // At the desired attitude the projection is the full force.
  EXPECT_NEAR(force_to_attitude(F, 0.0, math::R_WB(0.0, 10 * kDeg, 0.0), CascadeParams{}).u1, T, 1e-12);
  // F toward -Y_W: roll +phi (R e3 = [.., -s_phi, ..]).
  const Vector3d Fy(0.0, -T * std::sin(8 * kDeg), T * std::cos(8 * kDeg));
  c = force_to_attitude(Fy, 0.0, Matrix3d::Identity(), CascadeParams{});
  EXPECT_NEAR(c.phi_d, 8 * kDeg, 1e-12);
  EXPECT_NEAR(c.theta_d, 0.0, 1e-12);
  // Heading 90 deg: a force toward +Y_W is a pitch (body x points along +Y_W).
  const Vector3d Fyy(0.0, T * std::sin(8 * kDeg), T * std::cos(8 * kDeg));
  c = force_to_attitude(Fyy, 90 * kDeg, Matrix3d::Identity(), CascadeParams{});
  EXPECT_NEAR(c.theta_d, 8 * kDeg, 1e-12);
  EXPECT_NEAR(c.phi_d, 0.0, 1e-12);
  // The resulting attitude's body z axis is the force direction.
  const Vector3d z = math::R_WB(c.phi_d, c.theta_d, 90 * kDeg).col(2);
  EXPECT_TRUE(z.isApprox(Fyy.normalized(), 1e-12));
}

TEST(Cascade, TiltIsLimitedAndDownwardForceGivesNoThrust) {
  CascadeParams p;
  p.max_tilt_deg = 30.0;
  CascadeOutput c = force_to_attitude(Vector3d(20.0, 0.0, 1.0), 0.0, Matrix3d::Identity(), p);
  EXPECT_NEAR(c.theta_d, 30 * kDeg, 1e-12);
  c = force_to_attitude(Vector3d(0.0, 0.0, -5.0), 0.0, Matrix3d::Identity(), p);
  EXPECT_NEAR(c.u1, 0.0, 1e-12);
  EXPECT_NEAR(c.theta_d, 0.0, 1e-12);
  c = force_to_attitude(Vector3d(0.0, 0.0, 500.0), 0.0, Matrix3d::Identity(), p);
  EXPECT_NEAR(c.u1, p.u1_max, 1e-12);
}

}  // namespace
}  // namespace antiswing::control
