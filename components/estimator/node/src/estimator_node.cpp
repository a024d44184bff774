#include "antiswing/estimator_node/estimator_node.hpp"

#include "antiswing/config/yaml_loader.hpp"

#include <spdlog/spdlog.h>

#include <limits>

namespace antiswing::estimator_node {
namespace {

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

template <std::size_t N>
Eigen::Matrix<double, static_cast<int>(N), 1> vec(const std::array<double, N>& a) {
  Eigen::Matrix<double, static_cast<int>(N), 1> v;
  for (std::size_t i = 0; i < N; ++i) v[static_cast<int>(i)] = a[i];
  return v;
}

template <std::size_t N>
std::array<double, N> arr(const Eigen::Matrix<double, static_cast<int>(N), 1>& v) {
  std::array<double, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = v[static_cast<int>(i)];
  return a;
}

}  // namespace

EstimatorNodeConfig load_estimator_config(const std::string& config_file) {
  struct {
    EstimatorNodeConfig cfg;
  } s;
  if (config_file.empty()) {
    config::validate(s.cfg, "<defaults>");
  } else {
    s.cfg = config::load_file<EstimatorNodeConfig>(config_file);
  }
  return s.cfg;
}

void visit_config(config::Visitor& v, EstimatorNodeConfig& c) {
  using config::field;
  field(v, "rate_hz", c.rate_hz,
        {.unit = "Hz",
         .min = 10.0,
         .max = 2000.0,
         .description = "publication rate of vehicle/state (the control rate)"});
  field(v, "status_period_s", c.status_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "component/status heartbeat period"});
  field(v, "log_period_s", c.log_period_s,
        {.unit = "s", .min = 0.0, .max = 3600.0, .description = "at most one rejection warning per period"});
  field(v, "filter", c.filter, "the estimator core's noise model, gates, timeouts and limits (docs/estimator.md)");
}

EstimatorNode::EstimatorNode(bus::Bus& bus, const EstimatorNodeConfig& cfg)
    : cfg_(cfg),
      core_(cfg.filter),
      imu_sub_(bus.subscriber(bus::topics::kImu)),
      pose_sub_(bus.subscriber(bus::topics::kMocapPose)),
      swing_sub_(bus.subscriber(bus::topics::kSwing)),
      state_pub_(bus.publisher(bus::topics::kVehicleState)),
      heartbeat_(bus, "estimator", cfg.rate_hz, cfg.status_period_s) {
  imu_sub_.on_sample([this](const msg::ImuSample& m) {
    ++stats_.imu_received;
    const auto t = to_time(m.timestamp_sample());
    if (!t) return;
    if (!m.valid()) {
      ++stats_.sensor_invalid;
      handle(estimator::InputResult::kAbsurd, "sensors/imu flagged invalid", m.timestamp_sample());
      return;
    }
    handle(core_.add_imu({*t, vec(m.gyro_B()), vec(m.accel_B())}), "sensors/imu", m.timestamp_sample());
  });
  pose_sub_.on_sample([this](const msg::MocapPose& m) {
    ++stats_.poses_received;
    const auto t = to_time(m.timestamp_sample());
    if (!t) return;
    if (!m.tracking_valid()) {
      core_.note_pose_dropout();
      return;
    }
    const auto& q = m.q_WB();
    handle(core_.add_pose({*t, vec(m.p_WB()), Eigen::Quaterniond(q[0], q[1], q[2], q[3])}), "mocap/pose",
           m.timestamp_sample());
  });
  swing_sub_.on_sample([this](const msg::SwingState& m) {
    ++stats_.swings_received;
    const auto t = to_time(m.timestamp_sample());
    if (!t) return;
    if (!m.valid()) {
      ++stats_.sensor_invalid;
      handle(estimator::InputResult::kAbsurd, "payload/swing flagged invalid", m.timestamp_sample());
      return;
    }
    estimator::SwingMeasurement s;
    s.t_ns = *t;
    s.alpha = Vector2d(m.alpha_x(), m.alpha_y());
    s.alpha_rate = Vector2d(m.alpha_x_rate(), m.alpha_y_rate());
    handle(core_.add_swing(s), "payload/swing", m.timestamp_sample());
  });
}

std::optional<std::int64_t> EstimatorNode::to_time(std::uint64_t ts) {
  if (ts > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    ++stats_.bad_timestamps;
    handle(estimator::InputResult::kAbsurd, "timestamp_sample beyond int64 ns", ts);
    return std::nullopt;
  }
  return static_cast<std::int64_t>(ts);
}

void EstimatorNode::handle(estimator::InputResult r, const char* what, std::uint64_t ts) {
  if (r == estimator::InputResult::kAccepted || r == estimator::InputResult::kNotReady) return;
  last_reject_t_ns_ = now_ns_;
  if (!last_log_t_ns_ || now_ns_ - *last_log_t_ns_ >= to_ns(cfg_.log_period_s)) {
    spdlog::warn("rejected {} ({}, timestamp_sample {} ns); {} similar suppressed; {} rejected inputs in total", what,
                 estimator::to_string(r), ts, suppressed_logs_, rejected_inputs());
    last_log_t_ns_ = now_ns_;
    suppressed_logs_ = 0;
  } else {
    ++suppressed_logs_;
  }
}

std::uint64_t EstimatorNode::rejected_inputs() const {
  return core_.stats().rejected() + stats_.sensor_invalid + stats_.bad_timestamps;
}

runtime::Health EstimatorNode::health() const {
  const bool recent_reject = last_reject_t_ns_ && now_ns_ - *last_reject_t_ns_ < 1'000'000'000;
  return (!last_valid_ || recent_reject) ? runtime::Health::kDegraded : runtime::Health::kOk;
}

void EstimatorNode::step(std::int64_t t_ns, const runtime::LoopStats& loop) {
  now_ns_ = t_ns;
  imu_sub_.poll();
  pose_sub_.poll();
  swing_sub_.poll();
  const auto e = core_.estimate(t_ns);
  if (e) {
    msg::VehicleState s;
    s.timestamp_sample(static_cast<std::uint64_t>(std::max<std::int64_t>(e->t_ns, 0)));
    s.timestamp(static_cast<std::uint64_t>(std::max<std::int64_t>(t_ns, 0)));
    s.q(arr<8>(e->x.q));
    s.qd(arr<8>(e->x.qd));
    s.q_std(arr<8>(e->q_std));
    s.qd_std(arr<8>(e->qd_std));
    s.pose_valid(e->pose_valid);
    s.swing_valid(e->swing_valid);
    s.valid(e->valid);
    state_pub_.publish(s);
    ++stats_.published;
    last_valid_ = e->valid;
  } else {
    ++stats_.not_published;
    last_valid_ = false;
  }
  heartbeat_.update(t_ns, loop, health(), rejected_inputs());
}

void EstimatorNode::stop(std::int64_t t_ns, const runtime::LoopStats& loop) {
  heartbeat_.publish_stopping(t_ns, loop, rejected_inputs());
}

}  // namespace antiswing::estimator_node
