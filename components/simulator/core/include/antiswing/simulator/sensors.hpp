#pragma once
/// Seeded sensor models of the simulator (docs/model.md, "Sensors"):
///  - motion capture (OptiTrack, thesis 3.0.1: 120 Hz): pose of B with white noise,
///    a fixed latency and random dropouts (frames flagged not tracked);
///  - IMU: gyro (body rate) and accelerometer (specific force R_WB^T (a_WB - g_W),
///    body frame), each with white noise and a random-walk bias;
///  - the two-axis joystick potentiometer on the cable (thesis 3.0.1): the cable
///    direction in the BODY frame, as angles in the alpha convention, plus noise,
///    quantised by an N-bit ADC over +-span.
/// Sampling: a sensor samples at the first simulation step at or after each of its
/// nominal sample times k / rate; a sample becomes visible (is delivered) at the first
/// step at or after t_sample + latency. Times in seconds.
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>

#include <Eigen/Geometry>

#include "antiswing/config/schema.hpp"
#include "antiswing/math/types.hpp"

namespace antiswing::sim {

struct MocapConfig {
  bool enabled = true;
  double rate_hz = 120.0;               ///< Hz (thesis 3.0.1)
  double latency = 0.008;               ///< s, capture to delivery
  double position_noise_std = 0.0005;   ///< m per axis
  double attitude_noise_std_deg = 0.1;  ///< deg, small rotation per axis
  double dropout_probability = 0.01;    ///< per frame: rigid body not tracked
  /// Per frame: probability that a burst of lost frames starts (occlusion); 0 = none.
  double burst_probability = 0.0;
  int burst_frames = 0;  ///< burst length, frames: uniform in [1, burst_frames]
};
struct ImuConfig {
  bool enabled = true;
  double rate_hz = 500.0;             ///< Hz
  double latency = 0.001;             ///< s
  double gyro_noise_std = 0.005;      ///< rad/s per sample
  double gyro_bias_init_std = 0.005;  ///< rad/s
  double gyro_bias_walk = 1e-4;       ///< rad/s/sqrt(s)
  double accel_noise_std = 0.05;      ///< m/s^2 per sample
  double accel_bias_init_std = 0.05;  ///< m/s^2
  double accel_bias_walk = 1e-3;      ///< m/s^2/sqrt(s)
};
struct SwingSensorConfig {
  bool enabled = true;
  double rate_hz = 200.0;      ///< Hz
  double latency = 0.002;      ///< s
  double noise_std_deg = 0.1;  ///< deg, before quantisation
  int adc_bits = 10;           ///< ADC resolution, bits
  double span_deg = 80.0;      ///< +-span maps to the full ADC range, deg (beyond it the counts sit at a rail)
};
struct SensorConfig {
  MocapConfig mocap;
  ImuConfig imu;
  SwingSensorConfig swing;
};

void visit_config(config::Visitor& v, MocapConfig& c);
void visit_config(config::Visitor& v, ImuConfig& c);
void visit_config(config::Visitor& v, SwingSensorConfig& c);
void visit_config(config::Visitor& v, SensorConfig& c);

/// One motion-capture frame of the vehicle's rigid body.
struct MocapSample {
  double t_sample = 0.0;                                     ///< s, when the pose was captured
  double t_delivery = 0.0;                                   ///< s, when it became visible
  std::uint64_t frame = 0;                                   ///< frame number, +1 per capture (also for dropouts)
  bool tracking_valid = true;                                ///< false: dropout, pose fields are zero / identity
  Vector3d p_WB = Vector3d::Zero();                          ///< m, world
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< attitude of B in W
};
struct ImuSample {
  double t_sample = 0.0;
  double t_delivery = 0.0;
  Vector3d gyro_B = Vector3d::Zero();   ///< body angular rate, rad/s
  Vector3d accel_B = Vector3d::Zero();  ///< specific force, body frame, m/s^2
};
struct SwingSample {
  double t_sample = 0.0;
  double t_delivery = 0.0;
  std::array<int, 2> counts{0, 0};      ///< raw ADC counts of the two pot axes
  Vector2d angle_B = Vector2d::Zero();  ///< counts decoded with the calibration, rad (body frame)
};

/// What the sensors see at one instant.
struct SensorTruth {
  double t = 0.0;                   ///< s
  State8 state;                     ///< true 8-DoF state
  Vector8d qdd = Vector8d::Zero();  ///< true q''
  bool payload_attached = true;
};

/// Sensor sample times and delivery through a fixed latency.
template <class Sample>
class DelayLine {
 public:
  void push(const Sample& s) { queue_.push_back(s); }
  /// The newest sample with t_sample + latency <= t (older due ones are superseded and
  /// counted), t_delivery set to t.
  std::optional<Sample> pop(double t, double latency) {
    std::optional<Sample> out;
    while (!queue_.empty() && queue_.front().t_sample + latency <= t + 1e-12) {
      if (out) ++superseded_;
      out = queue_.front();
      queue_.pop_front();
    }
    if (out) out->t_delivery = t;
    return out;
  }
  void clear() { queue_.clear(); }
  std::uint64_t superseded() const { return superseded_; }

 private:
  std::deque<Sample> queue_;
  std::uint64_t superseded_ = 0;
};

class MocapModel {
 public:
  MocapModel(const MocapConfig& c, std::uint64_t seed);
  /// Samples if due at truth.t and returns the sample delivered at truth.t, if any.
  std::optional<MocapSample> update(const SensorTruth& truth);
  std::uint64_t dropouts() const { return dropouts_; }

 private:
  MocapConfig c_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::uint64_t next_index_ = 0;
  std::uint64_t dropouts_ = 0;
  int burst_left_ = 0;  // frames still lost in the current burst
  DelayLine<MocapSample> line_;
};

class ImuModel {
 public:
  ImuModel(const ImuConfig& c, std::uint64_t seed);
  std::optional<ImuSample> update(const SensorTruth& truth);
  const Vector3d& gyro_bias() const { return gyro_bias_; }
  const Vector3d& accel_bias() const { return accel_bias_; }

 private:
  Vector3d randn3();
  ImuConfig c_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uint64_t next_index_ = 0;
  double last_sample_t_ = 0.0;              // s
  Vector3d gyro_bias_ = Vector3d::Zero();   // rad/s
  Vector3d accel_bias_ = Vector3d::Zero();  // m/s^2
  DelayLine<ImuSample> line_;
};

class SwingSensorModel {
 public:
  SwingSensorModel(const SwingSensorConfig& c, std::uint64_t seed);
  std::optional<SwingSample> update(const SensorTruth& truth);
  /// ADC code of an angle (rad): round((angle/span + 1)/2 (2^bits - 1)), clamped.
  int encode(double angle) const;
  /// Angle (rad) of an ADC code under the same calibration.
  double decode(int counts) const;
  /// One ADC step, rad: 2 span / (2^bits - 1).
  double quantum() const;

 private:
  SwingSensorConfig c_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uint64_t next_index_ = 0;
  DelayLine<SwingSample> line_;
};

/// Cable direction of the swing angles as seen in the body frame, in the alpha
/// convention of docs/model.md: n_B = R_WB^T n_W(alpha),
/// beta_y = asin(n_B,y), beta_x = atan2(n_B,x, -n_B,z). Rad.
Vector2d cable_angles_body(const Vector8d& q);

/// splitmix64: derives independent stream seeds from one scenario seed.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace antiswing::sim
