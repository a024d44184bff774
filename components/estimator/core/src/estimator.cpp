#include "antiswing/estimator/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "antiswing/math/rotation.hpp"

namespace antiswing::estimator {
namespace {

// Error-state indices.
constexpr int kP = 0, kV = 3, kTh = 6, kBg = 9, kBa = 12;

Matrix3d skew(const Vector3d& w) {
  Matrix3d S;
  S << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return S;
}

/// Exp of a rotation vector (rad) as a unit quaternion.
Eigen::Quaterniond quat_exp(const Vector3d& th) {
  const double a = th.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * th.x(), 0.5 * th.y(), 0.5 * th.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, th / a));
}

/// Log of a unit quaternion as a rotation vector (rad), shortest rotation.
Vector3d quat_log(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vector3d u = q.vec();
  const double s = u.norm();
  if (s < 1e-12) return 2.0 * u;
  return 2.0 * std::atan2(s, q.w()) * u / s;
}

Vector3d g_W() { return Vector3d(0.0, 0.0, -math::kGravity); }

/// Euler-rate map inverse W^-1(phi, theta): [phi' theta' psi'] = W^-1 omega_B. cos(theta)
/// is kept at least 1e-3 in magnitude so the result stays finite near gimbal lock.
Matrix3d body_rate_to_euler_rate(double phi, double theta) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  double ct = std::cos(theta);
  if (std::abs(ct) < 1e-3) ct = ct < 0.0 ? -1e-3 : 1e-3;
  const double tt = std::sin(theta) / ct;
  Matrix3d Wi;
  Wi << 1.0, sf * tt, cf * tt,  //
      0.0, cf, -sf,             //
      0.0, sf / ct, cf / ct;
  return Wi;
}

template <int N>
bool finite_vec(const Eigen::Matrix<double, N, 1>& v) {
  return v.allFinite();
}

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("EstimatorParams: " + what);
}

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

/// The least-squares slope of the values over their times (per second), 0 for fewer than two.
/// Only the run's newest continuous stretch counts: the samples after the newest step between
/// consecutive ones faster than `max_rate` (per second; a jump, across which a slope is no
/// motion at all).
Vector3d run_slope(const std::vector<std::pair<std::int64_t, Vector3d>>& run, double max_rate) {
  std::size_t first = run.empty() ? 0 : run.size() - 1;
  while (first > 0) {
    const auto& [t1, v1] = run[first];
    const auto& [t0, v0] = run[first - 1];
    const double dt = static_cast<double>(t1 - t0) * 1e-9;
    if (!(dt > 0.0) || (v1 - v0).norm() > max_rate * dt) break;
    --first;
  }
  const std::size_t count = run.size() - first;
  if (count < 2) return Vector3d::Zero();
  const std::int64_t t0 = run.back().first;
  double st = 0.0;
  Vector3d sv = Vector3d::Zero();
  for (std::size_t i = first; i < run.size(); ++i) {
    st += static_cast<double>(run[i].first - t0) * 1e-9;
    sv += run[i].second;
  }
  const double n = static_cast<double>(count), tm = st / n;
  const Vector3d vm = sv / n;
  double stt = 0.0;
  Vector3d stv = Vector3d::Zero();
  for (std::size_t i = first; i < run.size(); ++i) {
    const double dt = static_cast<double>(run[i].first - t0) * 1e-9 - tm;
    stt += dt * dt;
    stv += dt * (run[i].second - vm);
  }
  return stt > 0.0 ? Vector3d(stv / stt) : Vector3d::Zero();
}

/// When consecutive gated measurements re-initialise their filter.
struct GateLimit {
  int count = 10;                             ///< this many (reset_after_rejections)
  std::optional<std::int64_t> last_fused_ns;  ///< the newest fused sample of the kind
  double timeout_s = 1.0;                     ///< the kind's validity timeout
  double max_rate = 30.0;                     ///< per s: a faster step within the run is a jump (run_slope)
};

/// A re-initialisation from a run of rejected measurements: the rate it restarts at
/// (run_slope); the run is emptied and the re-initialisation counted in `resets`.
Vector3d take_run_rate(std::vector<std::pair<std::int64_t, Vector3d>>& run, double max_rate, std::uint64_t& resets) {
  Vector3d rate = run_slope(run, max_rate);
  run.clear();
  ++resets;
  return rate;
}

/// The gate shared by the pose and the swing update: `update(a, true)` corrects with the
/// innovation gate; a rejection is counted in `gated` and kept in `run` (time, `value`). The
/// filter is re-initialised from the measurement (`a.reinit`, counted in `resets`) after
/// `limit.count` consecutive rejections, or sooner, from the third on, once the run reaches
/// half the kind's validity timeout after its newest fused sample: the gate alone must not
/// run the validity out while the sensor streams (a push on a light payload changes the swing
/// rate faster than the filter's model allows; with a 133 Hz stream and 8 ms of latency, 10
/// samples were past swing_timeout_s). The filter restarts with the rate the run moves at
/// (`a.reinit_rate`): the measurements disagreed with the filter, not with each other, so
/// their motion is the best rate there is (two-point initiation of a track, generalised to a
/// least-squares line). Returns false if the measurement was rejected (and not used for a
/// re-initialisation).
template <class A, class Run, class Update>
bool gated_update(A& a, const Vector3d& value, const GateLimit& limit, Run& run, std::uint64_t& gated,
                  std::uint64_t& resets, const Update& update) {
  if (update(a, true)) {
    run.clear();
    return true;
  }
  ++gated;
  run.emplace_back(a.m.t_ns, value);
  const std::int64_t since = limit.last_fused_ns.value_or(run.front().first);
  const bool long_run = run.size() >= 3 && static_cast<double>(a.m.t_ns - since) * 1e-9 >= 0.5 * limit.timeout_s;
  if (static_cast<int>(run.size()) < limit.count && !long_run) return false;
  a.reinit = true;
  a.reinit_rate = take_run_rate(run, limit.max_rate, resets);
  (void)update(a, false);
  return true;
}
}  // namespace

const char* to_string(InputResult r) {
  switch (r) {
    case InputResult::kAccepted: return "accepted";
    case InputResult::kNonFinite: return "non-finite";
    case InputResult::kOutOfOrder: return "out of order";
    case InputResult::kTooOld: return "too old";
    case InputResult::kAbsurd: return "absurd";
    case InputResult::kGated: return "gated outlier";
    case InputResult::kNotReady: return "not ready";
  }
  return "?";
}

void visit_config(config::Visitor& v, EstimatorParams& p) {
  using config::field;
  field(v, "gyro_noise_density", p.gyro_noise_density,
        {.unit = "rad/s/sqrt(Hz)", .min = 1e-7, .max = 1.0, .description = "gyro white-noise density"});
  field(v, "accel_noise_density", p.accel_noise_density,
        {.unit = "m/s^2/sqrt(Hz)", .min = 1e-6, .max = 10.0, .description = "accelerometer white-noise density"});
  field(v, "gyro_bias_walk", p.gyro_bias_walk,
        {.unit = "rad/s/sqrt(s)", .min = 1e-9, .max = 1.0, .description = "gyro bias random walk"});
  field(v, "accel_bias_walk", p.accel_bias_walk,
        {.unit = "m/s^2/sqrt(s)", .min = 1e-8, .max = 10.0, .description = "accelerometer bias random walk"});
  field(v, "mocap_position_std", p.mocap_position_std,
        {.unit = "m", .min = 1e-6, .max = 1.0, .description = "motion-capture position noise per axis"});
  field(v, "mocap_attitude_std_deg", p.mocap_attitude_std_deg,
        {.unit = "deg", .min = 1e-4, .max = 30.0, .description = "motion-capture attitude noise per axis"});
  field(v, "init_velocity_std", p.init_velocity_std,
        {.unit = "m/s", .min = 1e-4, .max = 100.0, .description = "initial velocity uncertainty"});
  field(v, "init_gyro_bias_std", p.init_gyro_bias_std,
        {.unit = "rad/s", .min = 1e-7, .max = 1.0, .description = "initial gyro bias uncertainty"});
  field(v, "init_accel_bias_std", p.init_accel_bias_std,
        {.unit = "m/s^2", .min = 1e-6, .max = 10.0, .description = "initial accelerometer bias uncertainty"});
  field(v, "cable_length", p.cable_length,
        {.unit = "m", .min = 0.05, .max = 10.0, .description = "cable length, attachment point to payload"});
  field(v, "swing_angle_std_deg", p.swing_angle_std_deg,
        {.unit = "deg", .min = 1e-3, .max = 20.0, .description = "noise of a measured swing angle (W)"});
  field(v, "swing_accel_noise_density", p.swing_accel_noise_density,
        {.unit = "rad/s^2/sqrt(Hz)",
         .min = 1e-4,
         .max = 1000.0,
         .description = "unmodelled swing angular acceleration (pushes, drag)"});
  field(v, "init_swing_rate_std", p.init_swing_rate_std,
        {.unit = "rad/s", .min = 1e-4, .max = 100.0, .description = "initial swing-rate uncertainty"});
  field(v, "use_swing_rate", p.use_swing_rate, "also fuse the swing rates the swing sensor measures");
  field(v, "swing_rate_std", p.swing_rate_std,
        {.unit = "rad/s", .min = 1e-4, .max = 100.0, .description = "noise of a measured swing rate (if fused)"});
  field(v, "pose_gate_chi2", p.pose_gate_chi2,
        {.unit = "-",
         .min = 1.0,
         .max = 1e6,
         .description = "Mahalanobis gate of a pose (squared distance, 6 DoF; 22.5 is p = 0.999)"});
  field(v, "swing_gate_chi2", p.swing_gate_chi2,
        {.unit = "-",
         .min = 1.0,
         .max = 1e6,
         .description = "Mahalanobis gate of a swing measurement (squared distance, 2 or 4 DoF)"});
  field(v, "reset_after_rejections", p.reset_after_rejections,
        {.unit = "-",
         .min = 1,
         .max = 1000,
         .description = "this many consecutive gated measurements of one kind re-initialise that filter from it, at "
                        "their own rate (sooner, from the third, once the run reaches half of the kind's validity "
                        "timeout)"});
  field(v, "history_s", p.history_s,
        {.unit = "s", .min = 0.01, .max = 2.0, .description = "how far back a late measurement is still fused"});
  field(v, "pose_timeout_s", p.pose_timeout_s,
        {.unit = "s",
         .min = 0.005,
         .max = 5.0,
         .description = "longest dead-reckoning on the IMU: no fused pose for this long, pose_valid false whatever "
                        "the covariance"});
  field(v, "max_position_std", p.max_position_std,
        {.unit = "m",
         .min = 1e-4,
         .max = 10.0,
         .description = "pose_valid false while the position 1-sigma (largest axis) exceeds this; the first pose "
                        "after that resets the position instead of being gated"});
  field(v, "imu_timeout_s", p.imu_timeout_s,
        {.unit = "s",
         .min = 0.001,
         .max = 5.0,
         .description = "no IMU sample for this long: pose_valid and swing_valid false (not below max_imu_gap_s)"});
  field(v, "swing_timeout_s", p.swing_timeout_s,
        {.unit = "s", .min = 0.005, .max = 5.0, .description = "no fused swing for this long: swing_valid false"});
  field(v, "max_imu_gap_s", p.max_imu_gap_s,
        {.unit = "s",
         .min = 0.001,
         .max = 5.0,
         .description = "a longer gap between IMU samples re-initialises the navigation filter"});
  field(v, "require_swing", p.require_swing, "valid needs swing_valid as well as pose_valid");
  field(v, "max_gyro", p.max_gyro,
        {.unit = "rad/s", .min = 0.1, .max = 1000.0, .description = "plausible |gyro| per axis"});
  field(v, "max_accel", p.max_accel,
        {.unit = "m/s^2", .min = 1.0, .max = 10000.0, .description = "plausible |accel| per axis"});
  field(v, "max_position", p.max_position,
        {.unit = "m", .min = 0.1, .max = 1e5, .description = "plausible |p_WB| per axis"});
  field(v, "max_speed", p.max_speed,
        {.unit = "m/s",
         .min = 0.1,
         .max = 1e4,
         .description = "fastest motion between consecutive poses: a re-initialisation takes its velocity from the "
                        "rejected poses after a faster step (a jump of the tracked body), not across it"});
  field(v, "max_swing_deg", p.max_swing_deg,
        {.unit = "deg", .min = 1.0, .max = 89.0, .description = "plausible |alpha| per axis"});
  field(v, "max_swing_rate", p.max_swing_rate,
        {.unit = "rad/s",
         .min = 0.1,
         .max = 1000.0,
         .description = "plausible |alpha'| per axis; also: swing measurements that step faster are a jump, which a "
                        "re-initialisation does not take its rate across (as max_speed for poses)"});
}

// ---- free functions ------------------------------------------------------------------------

Vector3d euler_zyx(const Matrix3d& R) {
  const double theta = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  return Vector3d(std::atan2(R(2, 1), R(2, 2)), theta, std::atan2(R(1, 0), R(0, 0)));
}

Vector2d swing_body_to_world(const Vector2d& b, const Matrix3d& R_WB) {
  const Vector3d n_B(std::sin(b.x()) * std::cos(b.y()), std::sin(b.y()), -std::cos(b.x()) * std::cos(b.y()));
  const Vector3d n = R_WB * n_B;
  return Vector2d(std::atan2(n.x(), -n.z()), std::asin(std::clamp(n.y(), -1.0, 1.0)));
}

Vector2d swing_acceleration(const Vector4d& s, const Vector3d& a, double L) {
  const double sx = std::sin(s[0]), cx = std::cos(s[0]);
  const double sy = std::sin(s[1]);
  const double cy = std::max(std::cos(s[1]), 1e-3);
  const double gz = math::kGravity + a.z();
  const double axdd = -(cx * a.x() + sx * gz) / (L * cy) + 2.0 * (sy / cy) * s[2] * s[3];
  const double aydd = (sx * sy * a.x() - cy * a.y() - cx * sy * gz) / L - sy * cy * s[2] * s[2];
  return Vector2d(axdd, aydd);
}

// ---- Estimator ------------------------------------------------------------------------------

Estimator::Estimator(const EstimatorParams& p) : p_(p) {
  const double pos[] = {p.gyro_noise_density,
                        p.accel_noise_density,
                        p.gyro_bias_walk,
                        p.accel_bias_walk,
                        p.mocap_position_std,
                        p.mocap_attitude_std_deg,
                        p.init_velocity_std,
                        p.init_gyro_bias_std,
                        p.init_accel_bias_std,
                        p.cable_length,
                        p.swing_angle_std_deg,
                        p.swing_accel_noise_density,
                        p.init_swing_rate_std,
                        p.swing_rate_std,
                        p.pose_gate_chi2,
                        p.swing_gate_chi2,
                        p.history_s,
                        p.pose_timeout_s,
                        p.max_position_std,
                        p.imu_timeout_s,
                        p.swing_timeout_s,
                        p.max_imu_gap_s,
                        p.max_gyro,
                        p.max_accel,
                        p.max_position,
                        p.max_speed,
                        p.max_swing_deg,
                        p.max_swing_rate};
  for (double x : pos) check(std::isfinite(x) && x > 0.0, "every noise, gate, time and limit must be finite and > 0");
  check(p.reset_after_rejections >= 1, "reset_after_rejections must be >= 1");
  check(p.max_swing_deg < 90.0, "max_swing_deg must be < 90");
}

void Estimator::reset() {
  history_.clear();
  pending_.clear();
  pending_imu_.reset();
  last_imu_t_.reset();
  last_pose_t_.reset();
  last_swing_t_.reset();
  last_pose_fused_t_.reset();
  last_swing_fused_t_.reset();
  pose_run_.clear();
  swing_run_.clear();
}

InputResult Estimator::count(InputResult r) {
  switch (r) {
    case InputResult::kNonFinite: ++stats_.non_finite; break;
    case InputResult::kOutOfOrder: ++stats_.out_of_order; break;
    case InputResult::kTooOld: ++stats_.too_old; break;
    case InputResult::kAbsurd: ++stats_.absurd; break;
    case InputResult::kNotReady: ++stats_.not_ready; break;
    default: break;
  }
  return r;
}

Vector3d Estimator::gyro_bias() const { return history_.empty() ? Vector3d::Zero() : history_.back().nav.bg; }
Vector3d Estimator::accel_bias() const { return history_.empty() ? Vector3d::Zero() : history_.back().nav.ba; }

bool Estimator::finite(const Node& n) const {
  return n.nav.p.allFinite() && n.nav.v.allFinite() && n.nav.q.coeffs().allFinite() && n.nav.bg.allFinite() &&
         n.nav.ba.allFinite() && n.nav.P.allFinite() && n.sw.s.allFinite() && n.sw.P.allFinite();
}

void Estimator::predict(const Node& from, Node& to) const {
  to.nav = from.nav;
  to.sw = from.sw;
  const double dt = static_cast<double>(to.t_ns - from.t_ns) * 1e-9;
  if (dt <= 0.0) return;
  Nav& n = to.nav;
  const Vector3d w = 0.5 * (from.gyro + to.gyro) - from.nav.bg;    // rad/s, B
  const Vector3d f = 0.5 * (from.accel + to.accel) - from.nav.ba;  // m/s^2, B
  const Matrix3d R0 = from.nav.q.toRotationMatrix();
  const Eigen::Quaterniond dq = quat_exp(w * dt);
  const Matrix3d R_mid = (from.nav.q * quat_exp(0.5 * w * dt)).toRotationMatrix();
  const Vector3d a_W = R_mid * f + g_W();
  n.p = from.nav.p + from.nav.v * dt + 0.5 * a_W * dt * dt;
  n.v = from.nav.v + a_W * dt;
  n.q = (from.nav.q * dq).normalized();

  // Error-state transition (first order) and process noise.
  Matrix15d F = Matrix15d::Identity();
  F.block<3, 3>(kP, kV) = Matrix3d::Identity() * dt;
  F.block<3, 3>(kV, kTh) = -R0 * skew(f) * dt;
  F.block<3, 3>(kV, kBa) = -R0 * dt;
  F.block<3, 3>(kTh, kTh) = dq.toRotationMatrix().transpose();
  F.block<3, 3>(kTh, kBg) = -Matrix3d::Identity() * dt;
  Matrix15d P = F * from.nav.P * F.transpose();
  const double qa = p_.accel_noise_density * p_.accel_noise_density * dt;
  const double qg = p_.gyro_noise_density * p_.gyro_noise_density * dt;
  const double qbg = p_.gyro_bias_walk * p_.gyro_bias_walk * dt;
  const double qba = p_.accel_bias_walk * p_.accel_bias_walk * dt;
  for (int i = 0; i < 3; ++i) {
    P(kP + i, kP + i) += qa * dt * dt / 3.0;
    P(kP + i, kV + i) += qa * dt / 2.0;
    P(kV + i, kP + i) += qa * dt / 2.0;
    P(kV + i, kV + i) += qa;
    P(kTh + i, kTh + i) += qg;
    P(kBg + i, kBg + i) += qbg;
    P(kBa + i, kBa + i) += qba;
  }
  n.P = 0.5 * (P + P.transpose());

  // Swing: the pendulum on the attachment point's acceleration (midpoint rule).
  if (from.sw.init) {
    const double L = p_.cable_length;
    const Vector4d& s0 = from.sw.s;
    auto deriv = [&](const Vector4d& s) {
      Vector4d d;
      d.head<2>() = s.tail<2>();
      d.tail<2>() = swing_acceleration(s, a_W, L);
      return d;
    };
    const Vector4d s_mid = s0 + 0.5 * dt * deriv(s0);
    to.sw.s = s0 + dt * deriv(s_mid);
    Matrix4d A = Matrix4d::Zero();
    A.block<2, 2>(0, 2) = Eigen::Matrix2d::Identity();
    for (int j = 0; j < 2; ++j) {  // d(acc)/d(angle, rate), central differences
      for (int k = 0; k < 2; ++k) {
        const int col = j == 0 ? k : 2 + k;
        Vector4d sp = s0, sm = s0;
        constexpr double h = 1e-6;
        sp[col] += h;
        sm[col] -= h;
        A.block<2, 1>(2, col) = (swing_acceleration(sp, a_W, L) - swing_acceleration(sm, a_W, L)) / (2.0 * h);
      }
    }
    const Matrix4d Fs = Matrix4d::Identity() + A * dt + 0.5 * A * A * dt * dt;
    Matrix4d Ps = Fs * from.sw.P * Fs.transpose();
    const double qs = p_.swing_accel_noise_density * p_.swing_accel_noise_density;
    for (int i = 0; i < 2; ++i) {
      Ps(i, i) += qs * dt * dt * dt / 3.0;
      Ps(i, 2 + i) += qs * dt * dt / 2.0;
      Ps(2 + i, i) += qs * dt * dt / 2.0;
      Ps(2 + i, 2 + i) += qs * dt;
    }
    to.sw.P = 0.5 * (Ps + Ps.transpose());
  }
}

void Estimator::init_nav_at(Node& n, const PoseMeasurement& m, bool keep_biases, const Vector3d& v) const {
  n.nav.p = m.p_WB;
  n.nav.q = m.q_WB.normalized();
  // The velocity restarts with init_velocity_std, at v: 0 at start-up, the rejected poses'
  // own motion at a re-initialisation (they disagreed with the filter, and a velocity kept
  // from before may be what disagreed).
  n.nav.v = v;
  if (!keep_biases) {
    n.nav.bg.setZero();
    n.nav.ba.setZero();
  }
  n.nav.P.setZero();
  const double sp = p_.mocap_position_std, sth = p_.mocap_attitude_std_deg * math::kDegToRad;
  for (int i = 0; i < 3; ++i) {
    n.nav.P(kP + i, kP + i) = sp * sp;
    n.nav.P(kV + i, kV + i) = p_.init_velocity_std * p_.init_velocity_std;
    n.nav.P(kTh + i, kTh + i) = sth * sth;
    n.nav.P(kBg + i, kBg + i) = p_.init_gyro_bias_std * p_.init_gyro_bias_std;
    n.nav.P(kBa + i, kBa + i) = p_.init_accel_bias_std * p_.init_accel_bias_std;
  }
}

void Estimator::reset_pose_at(Node& n, const PoseMeasurement& m) const {
  // Position and attitude taken from m (their correlations with the rest dropped), velocity
  // and biases kept with their covariance.
  n.nav.p = m.p_WB;
  n.nav.q = m.q_WB.normalized();
  const double sp = p_.mocap_position_std, sth = p_.mocap_attitude_std_deg * math::kDegToRad;
  for (const int b : {kP, kTh}) {
    n.nav.P.middleRows<3>(b).setZero();
    n.nav.P.middleCols<3>(b).setZero();
  }
  for (int i = 0; i < 3; ++i) {
    n.nav.P(kP + i, kP + i) = sp * sp;
    n.nav.P(kTh + i, kTh + i) = sth * sth;
  }
}

bool Estimator::pose_lost(const Node& n, std::int64_t t_ns) const {
  if (!last_pose_fused_t_) return true;
  if (static_cast<double>(t_ns - *last_pose_fused_t_) * 1e-9 > p_.pose_timeout_s) return true;
  const double var = n.nav.P.diagonal().segment<3>(kP).maxCoeff();
  return var > p_.max_position_std * p_.max_position_std;
}

bool Estimator::update_pose(Node& n, const Applied<PoseMeasurement>& a, bool gate) {
  const PoseMeasurement& m = a.m;
  if (a.reinit) {
    init_nav_at(n, m, true, a.reinit_rate);
    return true;
  }
  if (a.reset) {
    reset_pose_at(n, m);
    return true;
  }
  Nav& x = n.nav;
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = m.p_WB - x.p;
  r.tail<3>() = quat_log(x.q.conjugate() * m.q_WB);
  Eigen::Matrix<double, 6, 6> S;
  const int idx[6] = {kP, kP + 1, kP + 2, kTh, kTh + 1, kTh + 2};
  Eigen::Matrix<double, 15, 6> PHt;
  for (int j = 0; j < 6; ++j) PHt.col(j) = x.P.col(idx[j]);
  for (int i = 0; i < 6; ++i) S.row(i) = PHt.row(idx[i]);
  const double sp = p_.mocap_position_std, sth = p_.mocap_attitude_std_deg * math::kDegToRad;
  Eigen::Matrix<double, 6, 1> Rd;
  Rd << sp * sp, sp * sp, sp * sp, sth * sth, sth * sth, sth * sth;
  S.diagonal() += Rd;
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(S);
  if (llt.info() != Eigen::Success) return false;
  if (gate && r.dot(llt.solve(r)) > p_.pose_gate_chi2) return false;
  const Eigen::Matrix<double, 15, 6> K = llt.solve(PHt.transpose()).transpose();
  const Vector15d dx = K * r;
  // Joseph form: P = (I - K H) P (I - K H)^T + K R K^T.
  Matrix15d IKH = Matrix15d::Identity();
  for (int j = 0; j < 6; ++j) IKH.col(idx[j]) -= K.col(j);
  Matrix15d P = IKH * x.P * IKH.transpose() + K * Rd.asDiagonal() * K.transpose();
  // Inject and reset (the attitude error's frame moves with the correction).
  x.p += dx.segment<3>(kP);
  x.v += dx.segment<3>(kV);
  x.q = (x.q * quat_exp(dx.segment<3>(kTh))).normalized();
  x.bg += dx.segment<3>(kBg);
  x.ba += dx.segment<3>(kBa);
  Matrix15d G = Matrix15d::Identity();
  G.block<3, 3>(kTh, kTh) -= skew(0.5 * dx.segment<3>(kTh));
  P = G * P * G.transpose();
  x.P = 0.5 * (P + P.transpose());
  return true;
}

bool Estimator::update_swing(Node& n, const Applied<SwingMeasurement>& a, bool gate) {
  const SwingMeasurement& m = a.m;
  const bool rates = p_.use_swing_rate && m.alpha_rate.has_value();
  const double sa = p_.swing_angle_std_deg * math::kDegToRad;
  if (!n.sw.init || a.reinit) {
    n.sw.init = true;
    n.sw.s.head<2>() = m.alpha;
    // The measured rates if fused; else at a re-initialisation the gated run's slope, at
    // start-up 0 (both with init_swing_rate_std).
    n.sw.s.tail<2>() = rates ? *m.alpha_rate : Vector2d(a.reinit_rate.x(), a.reinit_rate.y());
    const double sr = rates ? p_.swing_rate_std : p_.init_swing_rate_std;
    n.sw.P = Vector4d(sa * sa, sa * sa, sr * sr, sr * sr).asDiagonal();
    return true;
  }
  Swing& x = n.sw;
  const int dim = rates ? 4 : 2;
  Eigen::VectorXd r(dim), Rd(dim);
  r.head<2>() = m.alpha - x.s.head<2>();
  Rd.head<2>().setConstant(sa * sa);
  if (rates) {
    r.tail<2>() = *m.alpha_rate - x.s.tail<2>();
    Rd.tail<2>().setConstant(p_.swing_rate_std * p_.swing_rate_std);
  }
  const Eigen::MatrixXd PHt = x.P.leftCols(dim);
  Eigen::MatrixXd S = x.P.topLeftCorner(dim, dim);
  S.diagonal() += Rd;
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return false;
  if (gate && r.dot(llt.solve(r)) > p_.swing_gate_chi2) return false;
  const Eigen::MatrixXd K = llt.solve(PHt.transpose()).transpose();
  x.s += K * r;
  Matrix4d IKH = Matrix4d::Identity();
  IKH.leftCols(dim) -= K;
  const Matrix4d P = IKH * x.P * IKH.transpose() + K * Rd.asDiagonal() * K.transpose();
  x.P = 0.5 * (P + P.transpose());
  return true;
}

std::size_t Estimator::insert_node(std::int64_t t) {
  // history_ is non-empty, front().t_ns < t <= back().t_ns.
  auto it =
      std::lower_bound(history_.begin(), history_.end(), t, [](const Node& n, std::int64_t tt) { return n.t_ns < tt; });
  const auto i = static_cast<std::size_t>(it - history_.begin());
  if (it != history_.end() && it->t_ns == t) return i;
  const Node& a = history_[i - 1];
  const Node& b = history_[i];
  Node n;
  n.t_ns = t;
  const double u = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  n.gyro = a.gyro + u * (b.gyro - a.gyro);
  n.accel = a.accel + u * (b.accel - a.accel);
  predict(a, n);
  history_.insert(history_.begin() + static_cast<std::ptrdiff_t>(i), std::move(n));
  return i;
}

void Estimator::apply_stored(Node& n) {
  if (n.pose) (void)update_pose(n, *n.pose, false);
  if (n.swing) (void)update_swing(n, *n.swing, false);
}

void Estimator::repropagate(std::size_t from) {
  for (std::size_t k = std::max<std::size_t>(from, 1); k < history_.size(); ++k) {
    predict(history_[k - 1], history_[k]);
    apply_stored(history_[k]);
    ++stats_.repropagated_nodes;
  }
}

void Estimator::prune() {
  if (history_.empty()) return;
  const std::int64_t horizon = history_.back().t_ns - to_ns(p_.history_s);
  while (history_.size() > 2 && history_[1].t_ns <= horizon) history_.pop_front();
}

void Estimator::check_finite() {
  if (!history_.empty() && !finite(history_.back())) {
    ++stats_.nav_resets;
    const auto imu = last_imu_;
    history_.clear();
    pending_.clear();
    pending_imu_ = imu;
  }
}

bool Estimator::fuse_pose(std::size_t i, const PoseMeasurement& m) {
  Node& n = history_[i];
  Applied<PoseMeasurement> a{m, false};
  if (pose_lost(n, m.t_ns)) {
    // Not valid any more (dead-reckoned too long, or too uncertain): nothing trustworthy to
    // gate against. A pose inside the gate is fused; one outside resets position and attitude
    // (the velocity kept: after a mocap gap it is the dead-reckoned one). Such resets belong
    // to the run of rejected poses like the gated ones: if the velocity is what disagrees (a
    // filter started or re-initialised on a vehicle that moves faster than init_velocity_std),
    // every reset is lost again within a few samples, and the run's re-initialisation at the
    // poses' own rate is what ends it.
    if (update_pose(n, a, true)) {
      pose_run_.clear();
    } else {
      pose_run_.emplace_back(m.t_ns, m.p_WB);
      if (static_cast<int>(pose_run_.size()) >= p_.reset_after_rejections) {
        a.reinit = true;
        a.reinit_rate = take_run_rate(pose_run_, p_.max_speed, stats_.nav_resets);
      } else {
        a.reset = true;
        ++stats_.pose_lost_resets;
      }
      (void)update_pose(n, a, false);
    }
  } else {
    const auto update = [&](const Applied<PoseMeasurement>& x, bool gate) { return update_pose(n, x, gate); };
    const GateLimit limit{p_.reset_after_rejections, last_pose_fused_t_, p_.pose_timeout_s, p_.max_speed};
    if (!gated_update(a, m.p_WB, limit, pose_run_, stats_.pose_gated, stats_.nav_resets, update)) return false;
  }
  n.pose = a;
  ++stats_.pose_accepted;
  last_pose_fused_t_ = std::max(last_pose_fused_t_.value_or(m.t_ns), m.t_ns);
  return true;
}

bool Estimator::fuse_swing(std::size_t i, const SwingMeasurement& m) {
  Node& n = history_[i];
  Applied<SwingMeasurement> a{m, false};
  const auto update = [&](const Applied<SwingMeasurement>& x, bool gate) { return update_swing(n, x, gate); };
  const Vector3d value(m.alpha.x(), m.alpha.y(), 0.0);
  const GateLimit limit{p_.reset_after_rejections, last_swing_fused_t_, p_.swing_timeout_s, p_.max_swing_rate};
  if (!gated_update(a, value, limit, swing_run_, stats_.swing_gated, stats_.swing_resets, update)) {
    return false;
  }
  n.swing = a;
  ++stats_.swing_accepted;
  last_swing_fused_t_ = std::max(last_swing_fused_t_.value_or(m.t_ns), m.t_ns);
  return true;
}

InputResult Estimator::add_imu(const ImuMeasurement& m) {
  if (!m.gyro_B.allFinite() || !m.accel_B.allFinite()) return count(InputResult::kNonFinite);
  if (last_imu_t_ && m.t_ns <= *last_imu_t_) return count(InputResult::kOutOfOrder);
  if (m.gyro_B.cwiseAbs().maxCoeff() > p_.max_gyro || m.accel_B.cwiseAbs().maxCoeff() > p_.max_accel)
    return count(InputResult::kAbsurd);
  if (!history_.empty() && m.t_ns < history_.back().t_ns) {
    // Older than a queued measurement's node: cannot happen (measurements newer than the
    // newest IMU sample wait in pending_), but a sample older than the newest node is refused.
    return count(InputResult::kOutOfOrder);
  }
  const bool gap = last_imu_t_ && static_cast<double>(m.t_ns - *last_imu_t_) * 1e-9 > p_.max_imu_gap_s;
  last_imu_t_ = m.t_ns;
  last_imu_ = m;
  ++stats_.imu_accepted;
  if (gap && !history_.empty()) {
    ++stats_.nav_resets;
    history_.clear();
    pending_.clear();
  }
  if (history_.empty()) {
    pending_imu_ = m;
    return InputResult::kAccepted;
  }
  if (m.t_ns == history_.back().t_ns) {
    // A measurement node at exactly this time: give it the real IMU values.
    history_.back().gyro = m.gyro_B;
    history_.back().accel = m.accel_B;
    repropagate(history_.size() - 1);
  } else {
    Node n;
    n.t_ns = m.t_ns;
    n.gyro = m.gyro_B;
    n.accel = m.accel_B;
    history_.push_back(std::move(n));
    // Measurements that waited for an IMU sample at or after their time.
    while (!pending_.empty() && pending_.front().t_ns < m.t_ns) {
      const Pending q = pending_.front();
      pending_.pop_front();
      const std::size_t i = insert_node(q.t_ns);
      if (q.pose) (void)fuse_pose(i, *q.pose);
      if (q.swing) (void)fuse_swing(i, to_world(i, *q.swing));
    }
    predict(history_[history_.size() - 2], history_.back());
  }
  while (!pending_.empty() && pending_.front().t_ns == m.t_ns) {
    const Pending q = pending_.front();
    pending_.pop_front();
    const std::size_t i = history_.size() - 1;
    if (q.pose) (void)fuse_pose(i, *q.pose);
    if (q.swing) (void)fuse_swing(i, to_world(i, *q.swing));
  }
  prune();
  check_finite();
  return InputResult::kAccepted;
}

SwingMeasurement Estimator::to_world(std::size_t i, const PendingSwing& s) const {
  if (!s.body) return s.m;
  SwingMeasurement w = s.m;
  w.alpha = swing_body_to_world(s.m.alpha, history_[i].nav.q.toRotationMatrix());
  w.alpha_rate.reset();
  return w;
}

InputResult Estimator::add_pose(const PoseMeasurement& m_in) {
  if (!m_in.p_WB.allFinite() || !m_in.q_WB.coeffs().allFinite()) return count(InputResult::kNonFinite);
  if (last_pose_t_ && m_in.t_ns <= *last_pose_t_) return count(InputResult::kOutOfOrder);
  const double qn = m_in.q_WB.norm();
  if (m_in.p_WB.cwiseAbs().maxCoeff() > p_.max_position || qn < 0.9 || qn > 1.1) return count(InputResult::kAbsurd);
  PoseMeasurement m = m_in;
  m.q_WB.normalize();
  if (history_.empty()) {
    // First pose (or after a reset): start the filter at the pose's time from the newest IMU sample.
    if (!pending_imu_ || std::abs(static_cast<double>(m.t_ns - pending_imu_->t_ns)) * 1e-9 > p_.max_imu_gap_s)
      return count(InputResult::kNotReady);
    last_pose_t_ = m.t_ns;
    Node n0;
    n0.t_ns = m.t_ns;
    n0.gyro = pending_imu_->gyro_B;
    n0.accel = pending_imu_->accel_B;
    init_nav_at(n0, m, false);
    n0.pose = Applied<PoseMeasurement>{m, true};
    history_.push_back(std::move(n0));
    if (pending_imu_->t_ns > m.t_ns) {
      Node n1;
      n1.t_ns = pending_imu_->t_ns;
      n1.gyro = pending_imu_->gyro_B;
      n1.accel = pending_imu_->accel_B;
      history_.push_back(std::move(n1));
      predict(history_[0], history_[1]);
    }
    pending_imu_.reset();
    ++stats_.pose_accepted;
    last_pose_fused_t_ = m.t_ns;
    return InputResult::kAccepted;
  }
  if (m.t_ns <= history_.front().t_ns) return count(InputResult::kTooOld);
  last_pose_t_ = m.t_ns;
  if (m.t_ns > history_.back().t_ns) {
    queue(Pending{m.t_ns, m, std::nullopt});
    return InputResult::kAccepted;
  }
  const std::size_t i = insert_node(m.t_ns);
  if (!fuse_pose(i, m)) return InputResult::kGated;
  repropagate(i + 1);
  check_finite();
  return InputResult::kAccepted;
}

InputResult Estimator::add_swing_checked(const SwingMeasurement& m, bool body) {
  if (!m.alpha.allFinite() || (m.alpha_rate && !m.alpha_rate->allFinite())) return count(InputResult::kNonFinite);
  if (last_swing_t_ && m.t_ns <= *last_swing_t_) return count(InputResult::kOutOfOrder);
  const double lim = p_.max_swing_deg * math::kDegToRad;
  if (m.alpha.cwiseAbs().maxCoeff() > lim || (m.alpha_rate && m.alpha_rate->cwiseAbs().maxCoeff() > p_.max_swing_rate))
    return count(InputResult::kAbsurd);
  if (history_.empty()) return count(InputResult::kNotReady);
  if (m.t_ns <= history_.front().t_ns) return count(InputResult::kTooOld);
  last_swing_t_ = m.t_ns;
  const PendingSwing s{m, body};
  if (m.t_ns > history_.back().t_ns) {
    queue(Pending{m.t_ns, std::nullopt, s});
    return InputResult::kAccepted;
  }
  const std::size_t i = insert_node(m.t_ns);
  if (!fuse_swing(i, to_world(i, s))) return InputResult::kGated;
  repropagate(i + 1);
  check_finite();
  return InputResult::kAccepted;
}

InputResult Estimator::add_swing(const SwingMeasurement& m) { return add_swing_checked(m, false); }

InputResult Estimator::add_swing_body(std::int64_t t_ns, const Vector2d& beta_B) {
  SwingMeasurement m;
  m.t_ns = t_ns;
  m.alpha = beta_B;
  return add_swing_checked(m, true);
}

void Estimator::queue(Pending q) {
  constexpr std::size_t kMaxPending = 64;
  auto it = std::upper_bound(pending_.begin(), pending_.end(), q.t_ns,
                             [](std::int64_t t, const Pending& p) { return t < p.t_ns; });
  pending_.insert(it, std::move(q));
  while (pending_.size() > kMaxPending) {
    pending_.pop_front();
    ++stats_.too_old;
  }
}

std::optional<Estimate> Estimator::estimate(std::int64_t t_now_ns) const {
  if (history_.empty()) return std::nullopt;
  const Node& n = history_.back();
  Estimate e;
  e.t_ns = n.t_ns;
  const Matrix3d R = n.nav.q.toRotationMatrix();
  const Vector3d eta = euler_zyx(R);
  const Matrix3d Wi = body_rate_to_euler_rate(eta.x(), eta.y());
  const Vector3d w_B = n.gyro - n.nav.bg;
  e.x.q.head<3>() = n.nav.p;
  e.x.q.segment<3>(3) = eta;
  e.x.qd.head<3>() = n.nav.v;
  e.x.qd.segment<3>(3) = Wi * w_B;
  const Matrix3d P_eta = Wi * n.nav.P.block<3, 3>(kTh, kTh) * Wi.transpose();
  // Rate uncertainty: the bias estimate's plus one sample's white noise at 500 Hz.
  const double g_sample = p_.gyro_noise_density * std::sqrt(500.0);
  const Matrix3d P_w = n.nav.P.block<3, 3>(kBg, kBg) + Matrix3d::Identity() * g_sample * g_sample;
  const Matrix3d P_etad = Wi * P_w * Wi.transpose();
  for (int i = 0; i < 3; ++i) {
    e.q_std[i] = std::sqrt(std::max(0.0, n.nav.P(kP + i, kP + i)));
    e.qd_std[i] = std::sqrt(std::max(0.0, n.nav.P(kV + i, kV + i)));
    e.q_std[3 + i] = std::sqrt(std::max(0.0, P_eta(i, i)));
    e.qd_std[3 + i] = std::sqrt(std::max(0.0, P_etad(i, i)));
  }
  if (n.sw.init) {
    e.x.q.tail<2>() = n.sw.s.head<2>();
    e.x.qd.tail<2>() = n.sw.s.tail<2>();
    for (int i = 0; i < 2; ++i) {
      e.q_std[6 + i] = std::sqrt(std::max(0.0, n.sw.P(i, i)));
      e.qd_std[6 + i] = std::sqrt(std::max(0.0, n.sw.P(2 + i, 2 + i)));
    }
  }
  auto fresh = [t_now_ns](const std::optional<std::int64_t>& t, double timeout) {
    return t && static_cast<double>(t_now_ns - *t) * 1e-9 <= timeout;
  };
  const bool imu_ok = fresh(last_imu_t_, p_.imu_timeout_s);
  // Dead-reckoning on the IMU stays valid while the position variance allows it, for at most
  // pose_timeout_s after the newest fused pose: the rule fuse_pose() also applies (pose_lost).
  e.pose_valid = imu_ok && !pose_lost(n, t_now_ns);
  e.swing_valid = imu_ok && n.sw.init && fresh(last_swing_fused_t_, p_.swing_timeout_s);
  e.valid = e.pose_valid && (e.swing_valid || !p_.require_swing);
  if (!e.x.q.allFinite() || !e.x.qd.allFinite() || !e.q_std.allFinite() || !e.qd_std.allFinite()) return std::nullopt;
  return e;
}

}  // namespace antiswing::estimator
