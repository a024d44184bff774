#pragma once
/// The state estimator core (docs/estimator.md): fuses motion-capture poses, IMU samples
/// and payload-swing measurements into q and q' of all 8 DoF (thesis eq. 2.1a,
/// q = [x y z phi theta psi alpha_x alpha_y]). No clock: every time is an argument (ns,
/// one time base for every input).
///
/// Two filters share one time line:
///  - navigation: an error-state (multiplicative) EKF. Nominal state p_WB, v_WB (W, m, m/s),
///    R_WB (quaternion), gyro bias b_g and accelerometer bias b_a (B, rad/s, m/s^2); error
///    state dx = [dp dv dtheta db_g db_a] (15), R_WB = R_hat Exp(dtheta) (dtheta in B).
///    Predicted with the IMU (trapezoidal mean of two consecutive samples):
///      p' = v,  v' = R (a_m - b_a) + g_W,  R' = R [w_m - b_g]x,  b' = random walk;
///    corrected with mocap position and attitude (6-D, Mahalanobis-gated, Joseph form).
///  - swing: an EKF on s = [alpha_x alpha_y alpha_x' alpha_y'] whose prediction is the
///    pendulum on the accelerating cable attachment point (docs/model.md convention):
///      ax'' = -(c_ax a_x + s_ax (g + a_z)) / (L c_ay) + 2 tan(ay) ax' ay'
///      ay'' = (s_ax s_ay a_x - c_ay a_y - c_ax s_ay (g + a_z)) / L - s_ay c_ay ax'^2
///    with a_W = R (a_m - b_a) + g_W from the navigation filter; corrected with the swing
///    angles in W (and optionally their rates), Mahalanobis-gated.
///
/// Latency: every IMU sample and every measurement is a node of a history of filter
/// snapshots (history_s long). A measurement with a sample time in the past is inserted at
/// its time (IMU input interpolated), the filters are restored from the snapshot before it,
/// corrected there, and re-propagated through every later node (re-applying the later
/// measurements that were accepted). The estimate refers to the newest IMU sample's time.
///
/// Inputs that are non-finite, out of order (not newer than the last of their kind), older
/// than the history, or absurd (outside the configured limits) are rejected and counted;
/// gated outliers are counted separately. The output is never non-finite: a filter whose
/// state becomes non-finite is reset and re-initialised by the next pose.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "antiswing/config/schema.hpp"
#include "antiswing/math/types.hpp"

namespace antiswing::estimator {

using Matrix15d = Eigen::Matrix<double, 15, 15>;
using Vector15d = Eigen::Matrix<double, 15, 1>;

/// Tuning and limits of the estimator (config/estimator.yaml, section `filter`).
struct EstimatorParams {
  // IMU noise model (continuous-time densities).
  double gyro_noise_density = 3e-4;   ///< rad/s/sqrt(Hz)
  double accel_noise_density = 3e-3;  ///< m/s^2/sqrt(Hz)
  double gyro_bias_walk = 2e-4;       ///< rad/s/sqrt(s)
  double accel_bias_walk = 2e-3;      ///< m/s^2/sqrt(s)
  // Motion capture noise.
  double mocap_position_std = 0.001;    ///< m per axis
  double mocap_attitude_std_deg = 0.2;  ///< deg per axis
  // Initial uncertainty (position and attitude start from the first pose).
  double init_velocity_std = 0.5;    ///< m/s
  double init_gyro_bias_std = 0.01;  ///< rad/s
  double init_accel_bias_std = 0.1;  ///< m/s^2
  // Swing filter.
  double cable_length = 0.6;               ///< m, attachment point to payload
  double swing_angle_std_deg = 0.2;        ///< deg, measured swing angle noise (W)
  double swing_accel_noise_density = 0.5;  ///< rad/s^2/sqrt(Hz), unmodelled swing acceleration
  double init_swing_rate_std = 1.0;        ///< rad/s
  bool use_swing_rate = false;             ///< also fuse the measured swing rates
  double swing_rate_std = 0.1;             ///< rad/s, measured swing rate noise (if used)
  // Gating (chi-square thresholds of the squared Mahalanobis distance).
  double pose_gate_chi2 = 30.0;     ///< 6 DoF; 22.5 is p = 0.999
  double swing_gate_chi2 = 25.0;    ///< 2 DoF (4 with rates); 13.8 is p = 0.999 for 2
  int reset_after_rejections = 10;  ///< consecutive gated measurements of one kind: re-initialise from it
  // Timing.
  double history_s = 0.3;  ///< s, how far back a late measurement is still fused
  /// s, longest dead-reckoning on the IMU alone: no fused pose for this long, pose not valid
  /// whatever the covariance says (the bound on the time a real loss of mocap stays valid).
  double pose_timeout_s = 1.0;
  /// m, pose not valid while the filter's position 1-sigma (largest axis) exceeds this: the
  /// validity of a dead-reckoned position follows from its variance (docs/estimator.md).
  double max_position_std = 0.02;
  /// s, no IMU sample for this long (judged at estimate()'s t_now): pose and swing not valid.
  /// Not below max_imu_gap_s: a shorter silence is a stall of the IMU's source (a late, then
  /// bunched delivery) that the filter integrates through once the samples arrive, and the
  /// state's age is in its timestamp_sample for the consumers (docs/estimator.md, "Validity").
  double imu_timeout_s = 0.1;
  double swing_timeout_s = 0.1;  ///< s, no swing measurement for this long: swing not valid
  double max_imu_gap_s = 0.1;    ///< s, a longer gap between IMU samples: navigation re-initialised
  bool require_swing = true;     ///< valid needs swing_valid as well as pose_valid
  // Plausibility limits (absurd inputs are rejected).
  double max_gyro = 35.0;       ///< rad/s
  double max_accel = 160.0;     ///< m/s^2
  double max_position = 100.0;  ///< m, |p| in W
  /// m/s, the fastest motion between consecutive poses: a re-initialisation takes its
  /// velocity from the rejected poses after the newest faster step (a jump of the tracked
  /// body, e.g. a reset of the simulator or a re-origin of the mocap), not across it.
  double max_speed = 30.0;
  double max_swing_deg = 85.0;   ///< deg, |alpha| per axis
  double max_swing_rate = 20.0;  ///< rad/s
};
void visit_config(config::Visitor& v, EstimatorParams& p);

/// One IMU sample (body frame B).
struct ImuMeasurement {
  std::int64_t t_ns = 0;                ///< sample time, ns
  Vector3d gyro_B = Vector3d::Zero();   ///< angular rate of B in W, in B, rad/s
  Vector3d accel_B = Vector3d::Zero();  ///< specific force in B, m/s^2
};

/// One motion-capture pose of B in W.
struct PoseMeasurement {
  std::int64_t t_ns = 0;                                     ///< exposure time, ns
  Vector3d p_WB = Vector3d::Zero();                          ///< m
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< unit (normalised if |q| in [0.9, 1.1])
};

/// Swing angles in the convention of docs/model.md, world frame.
struct SwingMeasurement {
  std::int64_t t_ns = 0;               ///< sample time, ns
  Vector2d alpha = Vector2d::Zero();   ///< [alpha_x alpha_y], rad
  std::optional<Vector2d> alpha_rate;  ///< rad/s, fused only if use_swing_rate
};

/// Why an input was not fused.
enum class InputResult : std::uint8_t {
  kAccepted = 0,
  kNonFinite,   ///< NaN or inf in a field
  kOutOfOrder,  ///< not newer than the last input of its kind
  kTooOld,      ///< older than the history (or than the filter's start)
  kAbsurd,      ///< outside the plausibility limits
  kGated,       ///< Mahalanobis outlier
  kNotReady,    ///< needs the navigation filter (no pose yet)
};
const char* to_string(InputResult r);

/// Counters of the estimator.
struct EstimatorStats {
  std::uint64_t imu_accepted = 0, pose_accepted = 0, swing_accepted = 0;
  std::uint64_t non_finite = 0, out_of_order = 0, too_old = 0, absurd = 0;
  std::uint64_t pose_gated = 0, swing_gated = 0;
  std::uint64_t not_ready = 0;   ///< swing before the first pose, IMU before the first pose
  std::uint64_t nav_resets = 0;  ///< navigation re-initialised (gap, divergence, rejections)
  /// Poses that failed the gate while the position was lost (not valid by pose_timeout_s or
  /// max_position_std): position and attitude reset to them instead of rejecting them (the
  /// reset_after_rejections-th rejected pose in a row re-initialises instead: nav_resets).
  std::uint64_t pose_lost_resets = 0;
  std::uint64_t swing_resets = 0;
  std::uint64_t pose_dropouts = 0;       ///< untracked frames reported with note_pose_dropout()
  std::uint64_t repropagated_nodes = 0;  ///< nodes re-propagated for late measurements
  /// Inputs that were refused (not the gated ones).
  [[nodiscard]] std::uint64_t rejected() const { return non_finite + out_of_order + too_old + absurd; }
};

/// What the estimator publishes.
struct Estimate {
  std::int64_t t_ns = 0;               ///< time the state refers to (newest IMU sample), ns
  State8 x;                            ///< q and q' (thesis eq. 2.1a)
  Vector8d q_std = Vector8d::Zero();   ///< 1-sigma of q from the filter covariance [m m m rad ...]
  Vector8d qd_std = Vector8d::Zero();  ///< 1-sigma of q' [m/s ... rad/s]
  /// q[0..5], q'[0..5] trustworthy: IMU fresh, a fused pose within pose_timeout_s and the
  /// position 1-sigma within max_position_std.
  bool pose_valid = false;
  bool swing_valid = false;  ///< q[6..7], q'[6..7] backed by fresh swing data
  bool valid = false;        ///< pose_valid and (swing_valid or !require_swing)
};

class Estimator {
 public:
  /// @throws std::invalid_argument if a parameter is non-finite or out of its range.
  explicit Estimator(const EstimatorParams& p = {});

  InputResult add_imu(const ImuMeasurement& m);
  InputResult add_pose(const PoseMeasurement& m);
  /// Swing in W (payload/swing).
  InputResult add_swing(const SwingMeasurement& m);
  /// Swing as the potentiometer sees it, in B (beta, docs/model.md "Sensors"), converted to
  /// W with the estimated attitude at the sample time: n_W = R_WB n_B(beta).
  InputResult add_swing_body(std::int64_t t_ns, const Vector2d& beta_B);
  /// A frame in which mocap lost the body (counted; the filter predicts on).
  void note_pose_dropout() { ++stats_.pose_dropouts; }

  /// The estimate at the newest IMU time, with validity judged at t_now_ns (ns, same
  /// time base as the inputs). nullopt before the first pose and IMU sample.
  [[nodiscard]] std::optional<Estimate> estimate(std::int64_t t_now_ns) const;
  void reset();

  [[nodiscard]] const EstimatorStats& stats() const { return stats_; }
  [[nodiscard]] const EstimatorParams& params() const { return p_; }
  [[nodiscard]] bool initialised() const { return !history_.empty(); }
  /// Estimated biases (B): gyro rad/s, accelerometer m/s^2.
  [[nodiscard]] Vector3d gyro_bias() const;
  [[nodiscard]] Vector3d accel_bias() const;
  /// Nodes in the history (for tests and benchmarks).
  [[nodiscard]] std::size_t history_size() const { return history_.size(); }

  struct Nav {
    Vector3d p = Vector3d::Zero(), v = Vector3d::Zero();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Vector3d bg = Vector3d::Zero(), ba = Vector3d::Zero();
    Matrix15d P = Matrix15d::Identity();
  };
  struct Swing {
    bool init = false;
    Vector4d s = Vector4d::Zero();  // [ax ay ax' ay'], rad, rad/s
    Matrix4d P = Matrix4d::Identity();
  };

 private:
  template <class M>
  struct Applied {
    M m;
    bool reinit = false;  // re-initialise the filter from m instead of correcting it
    /// With reinit: the rate the consecutive gated measurements before m move at (their
    /// least-squares slope, W; swing: the first two components), the velocity/swing rate the
    /// filter restarts with.
    Vector3d reinit_rate = Vector3d::Zero();
    bool reset = false;  // pose only: the filter was lost, position and attitude reset to m
  };
  struct PendingSwing {
    SwingMeasurement m;
    bool body = false;  // m.alpha is beta_B (pot angles in B), converted at the node's attitude
  };
  struct Pending {  // a measurement newer than the newest IMU sample, fused when one passes it
    std::int64_t t_ns = 0;
    std::optional<PoseMeasurement> pose;
    std::optional<PendingSwing> swing;
  };
  struct Node {
    std::int64_t t_ns = 0;
    Vector3d gyro = Vector3d::Zero(), accel = Vector3d::Zero();  // IMU input at t (interpolated at measurements)
    std::optional<Applied<PoseMeasurement>> pose;                // fused pose, re-applied on re-propagation
    std::optional<Applied<SwingMeasurement>> swing;              // fused swing (W), re-applied on re-propagation
    Nav nav;                                                     // after the updates at t
    Swing sw;
  };

  void predict(const Node& from, Node& to) const;
  /// Position and attitude from m, velocity v (init_velocity_std), biases kept if keep_biases.
  void init_nav_at(Node& n, const PoseMeasurement& m, bool keep_biases, const Vector3d& v = Vector3d::Zero()) const;
  void reset_pose_at(Node& n, const PoseMeasurement& m) const;
  /// The position at node n is lost at t_ns: no fused pose within pose_timeout_s before t_ns,
  /// or its position 1-sigma above max_position_std. The one rule behind pose_valid and behind
  /// the reset of fuse_pose().
  [[nodiscard]] bool pose_lost(const Node& n, std::int64_t t_ns) const;
  bool update_pose(Node& n, const Applied<PoseMeasurement>& a, bool gate);
  bool update_swing(Node& n, const Applied<SwingMeasurement>& a, bool gate);
  bool fuse_pose(std::size_t i, const PoseMeasurement& m);
  bool fuse_swing(std::size_t i, const SwingMeasurement& m);
  [[nodiscard]] SwingMeasurement to_world(std::size_t i, const PendingSwing& s) const;
  InputResult add_swing_checked(const SwingMeasurement& m, bool body);
  void queue(Pending q);
  /// Inserts a node at t (front time < t <= back time; an existing node at t is reused), returns its index.
  std::size_t insert_node(std::int64_t t);
  void apply_stored(Node& n);
  void repropagate(std::size_t from);
  void prune();
  void check_finite();
  InputResult count(InputResult r);
  [[nodiscard]] bool finite(const Node& n) const;

  EstimatorParams p_;
  std::deque<Node> history_;                              // oldest first; back() is the current state (newest IMU time)
  std::deque<Pending> pending_;                           // sorted by time
  std::optional<ImuMeasurement> pending_imu_, last_imu_;  // newest IMU sample (before the first pose / ever)
  std::optional<std::int64_t> last_imu_t_, last_pose_t_, last_swing_t_;  // ns, newest input of each kind
  std::optional<std::int64_t> last_pose_fused_t_, last_swing_fused_t_;   // ns, newest fused sample time
  /// The consecutive gated measurements of each kind since the last fused one: sample time
  /// (ns) and value (pose: p_WB; swing: alpha in W, third component 0).
  using RejectedRun = std::vector<std::pair<std::int64_t, Vector3d>>;
  RejectedRun pose_run_, swing_run_;
  EstimatorStats stats_;
};

/// Z-Y-X Euler angles [phi theta psi] of R_WB (thesis eq. 2.2), rad.
Vector3d euler_zyx(const Matrix3d& R_WB);
/// Swing angles in W of a cable seen at angles beta_B in B (docs/model.md): n_W = R_WB n_B.
Vector2d swing_body_to_world(const Vector2d& beta_B, const Matrix3d& R_WB);
/// The pendulum's angular acceleration [ax'' ay''] at s = [ax ay ax' ay'] under attachment
/// acceleration a_W (m/s^2, W), cable length L (m): the equations of the header comment.
Vector2d swing_acceleration(const Vector4d& s, const Vector3d& a_W, double L);

}  // namespace antiswing::estimator
