#include "antiswing/simulator/sensors.hpp"

#include <algorithm>
#include <cmath>

#include "antiswing/math/rotation.hpp"
#include "antiswing/simulator/plant.hpp"

namespace antiswing::sim {
namespace {

/// First simulation time >= the k-th nominal sample time of a sensor at `rate`.
bool due(double t, std::uint64_t next_index, double rate) { return t + 1e-9 >= static_cast<double>(next_index) / rate; }

/// Skips sample indices that lie in the past (e.g. after a long step), keeps the next.
std::uint64_t next_after(double t, double rate) { return static_cast<std::uint64_t>(std::floor(t * rate + 1e-9)) + 1; }

}  // namespace

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void visit_config(config::Visitor& v, MocapConfig& c) {
  using config::field;
  field(v, "enabled", c.enabled, "produce motion-capture frames");
  field(v, "rate_hz", c.rate_hz, {.unit = "Hz", .min = 1.0, .max = 1000.0, .description = "frame rate"});
  field(v, "latency", c.latency, {.unit = "s", .min = 0.0, .max = 1.0, .description = "capture to delivery"});
  field(v, "position_noise_std", c.position_noise_std,
        {.unit = "m", .min = 0.0, .max = 1.0, .description = "white position noise per axis"});
  field(v, "attitude_noise_std_deg", c.attitude_noise_std_deg,
        {.unit = "deg", .min = 0.0, .max = 30.0, .description = "white attitude noise per axis"});
  field(v, "dropout_probability", c.dropout_probability,
        {.unit = "-", .min = 0.0, .max = 1.0, .description = "probability a frame has the body not tracked"});
  field(v, "burst_probability", c.burst_probability,
        {.unit = "-", .min = 0.0, .max = 1.0, .description = "per frame: probability a burst of lost frames starts"});
  field(v, "burst_frames", c.burst_frames,
        {.unit = "frames", .min = 0, .max = 100000, .description = "burst length: uniform in [1, burst_frames]"});
}

void visit_config(config::Visitor& v, ImuConfig& c) {
  using config::field;
  field(v, "enabled", c.enabled, "produce IMU samples");
  field(v, "rate_hz", c.rate_hz, {.unit = "Hz", .min = 1.0, .max = 10000.0, .description = "sample rate"});
  field(v, "latency", c.latency, {.unit = "s", .min = 0.0, .max = 1.0, .description = "sample to delivery"});
  field(v, "gyro_noise_std", c.gyro_noise_std,
        {.unit = "rad/s", .min = 0.0, .max = 10.0, .description = "gyro white noise per sample"});
  field(v, "gyro_bias_init_std", c.gyro_bias_init_std,
        {.unit = "rad/s", .min = 0.0, .max = 10.0, .description = "std of the initial gyro bias"});
  field(v, "gyro_bias_walk", c.gyro_bias_walk,
        {.unit = "rad/s/sqrt(s)", .min = 0.0, .max = 10.0, .description = "gyro bias random walk"});
  field(v, "accel_noise_std", c.accel_noise_std,
        {.unit = "m/s^2", .min = 0.0, .max = 100.0, .description = "accelerometer white noise per sample"});
  field(v, "accel_bias_init_std", c.accel_bias_init_std,
        {.unit = "m/s^2", .min = 0.0, .max = 100.0, .description = "std of the initial accelerometer bias"});
  field(v, "accel_bias_walk", c.accel_bias_walk,
        {.unit = "m/s^2/sqrt(s)", .min = 0.0, .max = 100.0, .description = "accelerometer bias random walk"});
}

void visit_config(config::Visitor& v, SwingSensorConfig& c) {
  using config::field;
  field(v, "enabled", c.enabled, "produce joystick-potentiometer samples");
  field(v, "rate_hz", c.rate_hz, {.unit = "Hz", .min = 1.0, .max = 10000.0, .description = "ADC sample rate"});
  field(v, "latency", c.latency, {.unit = "s", .min = 0.0, .max = 1.0, .description = "sample to delivery"});
  field(v, "noise_std_deg", c.noise_std_deg,
        {.unit = "deg", .min = 0.0, .max = 10.0, .description = "angle noise before quantisation"});
  field(v, "adc_bits", c.adc_bits, {.unit = "bit", .min = 4, .max = 24, .description = "ADC resolution"});
  field(v, "span_deg", c.span_deg,
        {.unit = "deg", .min = 1.0, .max = 89.0, .description = "+-span maps to the full ADC range"});
}

void visit_config(config::Visitor& v, SensorConfig& c) {
  using config::field;
  field(v, "mocap", c.mocap, "motion capture (OptiTrack)");
  field(v, "imu", c.imu, "inertial measurement unit");
  field(v, "swing", c.swing, "two-axis joystick potentiometer on the cable");
}

// ---- motion capture ---------------------------------------------------------

MocapModel::MocapModel(const MocapConfig& c, std::uint64_t seed) : c_(c), rng_(seed) {}

std::optional<MocapSample> MocapModel::update(const SensorTruth& truth) {
  if (!c_.enabled) return std::nullopt;
  if (due(truth.t, next_index_, c_.rate_hz)) {
    MocapSample s;
    s.t_sample = truth.t;
    s.frame = next_index_;
    next_index_ = std::max(next_index_ + 1, next_after(truth.t, c_.rate_hz));
    // Draw every random number each frame so a dropout does not shift the stream.
    const Vector3d n_p(normal_(rng_), normal_(rng_), normal_(rng_));
    const Vector3d n_r(normal_(rng_), normal_(rng_), normal_(rng_));
    bool drop = uniform_(rng_) < c_.dropout_probability;
    // Bursts draw from the stream only when enabled (runs without bursts are unchanged).
    if (c_.burst_probability > 0.0 && c_.burst_frames > 0) {
      if (burst_left_ == 0 && uniform_(rng_) < c_.burst_probability)
        burst_left_ = 1 + static_cast<int>(uniform_(rng_) * c_.burst_frames) % c_.burst_frames;
      if (burst_left_ > 0) {
        drop = true;
        --burst_left_;
      }
    }
    if (drop) {
      s.tracking_valid = false;
      ++dropouts_;
    } else {
      const auto& q = truth.state.q;
      s.p_WB = q.head<3>() + c_.position_noise_std * n_p;
      const Vector3d dtheta = c_.attitude_noise_std_deg * math::kDegToRad * n_r;
      const Matrix3d R = math::R_WB(q[idx::kPhi], q[idx::kTheta], q[idx::kPsi]);
      const double angle = dtheta.norm();
      const Eigen::AngleAxisd noise(angle, angle > 0.0 ? Vector3d(dtheta / angle) : Vector3d::UnitX());
      s.q_WB = Eigen::Quaterniond(noise.toRotationMatrix() * R).normalized();
    }
    line_.push(s);
  }
  return line_.pop(truth.t, c_.latency);
}

// ---- IMU --------------------------------------------------------------------

ImuModel::ImuModel(const ImuConfig& c, std::uint64_t seed) : c_(c), rng_(seed) {
  gyro_bias_ = c_.gyro_bias_init_std * randn3();
  accel_bias_ = c_.accel_bias_init_std * randn3();
}

Vector3d ImuModel::randn3() { return Vector3d(normal_(rng_), normal_(rng_), normal_(rng_)); }

std::optional<ImuSample> ImuModel::update(const SensorTruth& truth) {
  if (!c_.enabled) return std::nullopt;
  if (due(truth.t, next_index_, c_.rate_hz)) {
    const double h = std::max(0.0, truth.t - last_sample_t_);
    last_sample_t_ = truth.t;
    next_index_ = std::max(next_index_ + 1, next_after(truth.t, c_.rate_hz));
    gyro_bias_ += c_.gyro_bias_walk * std::sqrt(h) * randn3();
    accel_bias_ += c_.accel_bias_walk * std::sqrt(h) * randn3();
    const auto& q = truth.state.q;
    const Matrix3d R = math::R_WB(q[idx::kPhi], q[idx::kTheta], q[idx::kPsi]);
    const Matrix3d W = math::euler_rate_to_body_rate(q[idx::kPhi], q[idx::kTheta]);
    ImuSample s;
    s.t_sample = truth.t;
    s.gyro_B = W * truth.state.qd.segment<3>(3) + gyro_bias_ + c_.gyro_noise_std * randn3();
    const Vector3d a_W = truth.qdd.head<3>() + Vector3d(0.0, 0.0, math::kGravity);
    s.accel_B = R.transpose() * a_W + accel_bias_ + c_.accel_noise_std * randn3();
    line_.push(s);
  }
  return line_.pop(truth.t, c_.latency);
}

// ---- joystick potentiometer -------------------------------------------------

Vector2d cable_angles_body(const Vector8d& q) {
  const Matrix3d R = math::R_WB(q[idx::kPhi], q[idx::kTheta], q[idx::kPsi]);
  const Vector3d n_B = R.transpose() * payload_offset(q[idx::kAlphaX], q[idx::kAlphaY], 1.0);
  return Vector2d(std::atan2(n_B.x(), -n_B.z()), std::asin(std::clamp(n_B.y(), -1.0, 1.0)));
}

SwingSensorModel::SwingSensorModel(const SwingSensorConfig& c, std::uint64_t seed) : c_(c), rng_(seed) {}

double SwingSensorModel::quantum() const {
  const double full = std::ldexp(1.0, c_.adc_bits) - 1.0;
  return 2.0 * c_.span_deg * math::kDegToRad / full;
}

int SwingSensorModel::encode(double angle) const {
  const double full = std::ldexp(1.0, c_.adc_bits) - 1.0;
  const double span = c_.span_deg * math::kDegToRad;
  if (!std::isfinite(angle)) return static_cast<int>(std::lround(0.5 * full));
  const double code = std::round((angle / span + 1.0) * 0.5 * full);
  return static_cast<int>(std::clamp(code, 0.0, full));
}

double SwingSensorModel::decode(int counts) const {
  const double full = std::ldexp(1.0, c_.adc_bits) - 1.0;
  return (2.0 * static_cast<double>(counts) / full - 1.0) * c_.span_deg * math::kDegToRad;
}

std::optional<SwingSample> SwingSensorModel::update(const SensorTruth& truth) {
  if (!c_.enabled) return std::nullopt;
  if (due(truth.t, next_index_, c_.rate_hz)) {
    next_index_ = std::max(next_index_ + 1, next_after(truth.t, c_.rate_hz));
    // Without a payload the stick rests at its centre.
    const Vector2d beta = truth.payload_attached ? cable_angles_body(truth.state.q) : Vector2d::Zero();
    const double sigma = c_.noise_std_deg * math::kDegToRad;
    SwingSample s;
    s.t_sample = truth.t;
    for (int i = 0; i < 2; ++i) {
      s.counts[static_cast<std::size_t>(i)] = encode(beta[i] + sigma * normal_(rng_));
      s.angle_B[i] = decode(s.counts[static_cast<std::size_t>(i)]);
    }
    line_.push(s);
  }
  return line_.pop(truth.t, c_.latency);
}

}  // namespace antiswing::sim
