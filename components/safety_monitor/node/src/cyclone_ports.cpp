#include "antiswing/safety_monitor/cyclone_ports.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "antiswing/bus/text.hpp"

namespace antiswing::safety_monitor {
namespace {

using safety::WatchedTopic;

/// One Cyclone reader of T with its DDS statuses.
template <class T>
class Reader {
 public:
  Reader(bus::CycloneParticipant& dp, const bus::CycloneTopic<T>& topic) {
    const std::string name(topic.info.name);
    topic_ = dds_create_topic(dp.handle(), topic.descriptor, name.c_str(), nullptr, nullptr);
    if (topic_ < 0)
      throw std::runtime_error("Cyclone DDS: cannot create topic " + name + ": " + dds_strretcode(topic_));
    dds_qos_t* q = bus::make_cyclone_qos(topic.info.qos);
    reader_ = dds_create_reader(dp.handle(), topic_, q, nullptr);
    dds_delete_qos(q);
    if (reader_ < 0)
      throw std::runtime_error("Cyclone DDS: cannot create reader on " + name + ": " + dds_strretcode(reader_));
  }
  ~Reader() { dds_delete(reader_); }
  dds_entity_t topic() const { return topic_; }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Calls sink(sample) for every valid sample taken, oldest first.
  template <class F>
  void take(F&& sink) {
    T sample{};
    void* samples[1] = {&sample};  // fixed-size types: Cyclone copies into our buffer
    dds_sample_info_t info{};
    while (dds_take(reader_, samples, &info, 1, 1) > 0) {
      if (info.valid_data) sink(sample);
    }
  }
  safety::ReaderStatus status() const {
    safety::ReaderStatus st;
    dds_requested_deadline_missed_status_t dl{};
    if (dds_get_requested_deadline_missed_status(reader_, &dl) == DDS_RETCODE_OK)
      st.deadline_missed_total = dl.total_count;
    dds_liveliness_changed_status_t lv{};
    if (dds_get_liveliness_changed_status(reader_, &lv) == DDS_RETCODE_OK) st.alive_writers = lv.alive_count;
    return st;
  }

 private:
  dds_entity_t topic_ = 0;
  dds_entity_t reader_ = 0;
};

template <std::size_t N>
std::array<double, N> to_array(const double (&a)[N]) {
  std::array<double, N> out{};
  std::copy(a, a + N, out.begin());
  return out;
}

std::size_t idx(WatchedTopic t) { return static_cast<std::size_t>(t); }

}  // namespace

struct CycloneMonitorPorts::Impl {
  explicit Impl(bus::CycloneParticipant& dp)
      : pose(dp, bus::cyclone_topics::kMocapPose),
        imu(dp, bus::cyclone_topics::kImu),
        swing(dp, bus::cyclone_topics::kSwing),
        state(dp, bus::cyclone_topics::kVehicleState),
        setpoint(dp, bus::cyclone_topics::kSetpoint),
        wrench(dp, bus::cyclone_topics::kControlWrench),
        motors(dp, bus::cyclone_topics::kMotors),
        allocation(dp, bus::cyclone_topics::kAllocation),
        component(dp, bus::cyclone_topics::kComponentStatus),
        mixer(dp, bus::cyclone_topics::kMixerStatus),
        safety_pub(dp.publisher(bus::cyclone_topics::kSafetyStatus)) {
    // The heartbeat writer shares the component/status topic entity of the reader above.
    dds_qos_t* q = bus::make_cyclone_qos(bus::cyclone_topics::kComponentStatus.info.qos);
    heartbeat_writer = dds_create_writer(dp.handle(), component.topic(), q, nullptr);
    dds_delete_qos(q);
    if (heartbeat_writer < 0) {
      throw std::runtime_error(std::string("Cyclone DDS: cannot create writer on component/status: ") +
                               dds_strretcode(heartbeat_writer));
    }
  }
  ~Impl() { dds_delete(heartbeat_writer); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  Reader<antiswing_msg_MocapPose> pose;
  Reader<antiswing_msg_ImuSample> imu;
  Reader<antiswing_msg_SwingState> swing;
  Reader<antiswing_msg_VehicleState> state;
  Reader<antiswing_msg_Setpoint> setpoint;
  Reader<antiswing_msg_ControlWrench> wrench;
  Reader<antiswing_msg_MotorCommand> motors;
  Reader<antiswing_msg_AllocationStatus> allocation;
  Reader<antiswing_msg_ComponentStatus> component;
  Reader<antiswing_msg_MixerStatus> mixer;
  bus::Publisher<antiswing_msg_SafetyStatus> safety_pub;
  dds_entity_t heartbeat_writer = 0;
};

CycloneMonitorPorts::CycloneMonitorPorts(bus::CycloneParticipant& dp) : impl_(std::make_unique<Impl>(dp)) {}
CycloneMonitorPorts::~CycloneMonitorPorts() = default;

void CycloneMonitorPorts::read(MonitorInputs& in) {
  auto& m = *impl_;
  in.readers[idx(WatchedTopic::kMocapPose)] = m.pose.status();
  in.readers[idx(WatchedTopic::kImu)] = m.imu.status();
  in.readers[idx(WatchedTopic::kSwing)] = m.swing.status();
  in.readers[idx(WatchedTopic::kVehicleState)] = m.state.status();
  in.readers[idx(WatchedTopic::kSetpoint)] = m.setpoint.status();
  in.readers[idx(WatchedTopic::kControlWrench)] = m.wrench.status();
  in.readers[idx(WatchedTopic::kMotors)] = m.motors.status();
  in.readers[idx(WatchedTopic::kAllocation)] = m.allocation.status();
  in.readers[idx(WatchedTopic::kComponentStatus)] = m.component.status();
  in.readers[idx(WatchedTopic::kMixerStatus)] = m.mixer.status();

  m.pose.take([&in](const antiswing_msg_MocapPose& s) {
    in.poses.push_back({s.timestamp_sample, to_array(s.p_WB), to_array(s.q_WB), s.mean_marker_error, s.tracking_valid});
  });
  m.imu.take([&in](const antiswing_msg_ImuSample& s) {
    in.generic.push_back(
        {WatchedTopic::kImu,
         {s.timestamp_sample, {s.gyro_B[0], s.gyro_B[1], s.gyro_B[2], s.accel_B[0], s.accel_B[1], s.accel_B[2]}}});
  });
  m.swing.take([&in](const antiswing_msg_SwingState& s) {
    in.swings.push_back({s.timestamp_sample, s.alpha_x, s.alpha_y, s.alpha_x_rate, s.alpha_y_rate, s.valid});
  });
  m.state.take([&in](const antiswing_msg_VehicleState& s) {
    in.states.push_back({s.timestamp_sample, to_array(s.q), to_array(s.qd), s.pose_valid, s.swing_valid, s.valid});
  });
  m.setpoint.take([&in](const antiswing_msg_Setpoint& s) {
    in.setpoints.push_back({s.timestamp_sample, to_array(s.p_WB), s.psi});
  });
  m.wrench.take([&in](const antiswing_msg_ControlWrench& s) {
    in.generic.push_back(
        {WatchedTopic::kControlWrench, {s.timestamp_sample, {s.u1, s.tau_B[0], s.tau_B[1], s.tau_B[2]}}});
  });
  m.motors.take([&in](const antiswing_msg_MotorCommand& s) {
    in.generic.push_back(
        {WatchedTopic::kMotors, {s.timestamp_sample, {s.omega[0], s.omega[1], s.omega[2], s.omega[3]}}});
  });
  m.allocation.take([&in](const antiswing_msg_AllocationStatus& s) {
    in.allocations.push_back({s.timestamp_sample, to_array(s.unallocated), s.saturated});
  });
  m.component.take([&in](const antiswing_msg_ComponentStatus& s) {
    in.heartbeats.push_back({s.timestamp_sample,
                             std::string(bus::get_text(s.name)),
                             s.health,
                             {s.rate_hz, s.period_mean_s, s.period_max_s, s.period_jitter_s}});
  });
  m.mixer.take([&in](const antiswing_msg_MixerStatus& s) { in.mixers.push_back({s.timestamp_sample, s.state}); });
}

antiswing_msg_SafetyStatus to_message(std::int64_t t_ns, const safety::Decision& d) {
  antiswing_msg_SafetyStatus s{};
  s.timestamp_sample = static_cast<std::uint64_t>(t_ns);
  s.timestamp = static_cast<std::uint64_t>(t_ns);
  s.state = static_cast<std::uint8_t>(d.state);
  s.previous_state = static_cast<std::uint8_t>(d.previous);
  s.violated_rules = d.violated;
  s.cause_rules = d.cause;
  s.worst_rule = d.worst_rule;
  s.worst_value = d.worst_value;
  s.worst_limit = d.worst_limit;
  s.transitions = d.transitions;
  s.non_finite_samples = d.non_finite_samples;
  bus::set_text(s.reason, d.reason);
  return s;
}

void CycloneMonitorPorts::publish(std::int64_t t_ns, const safety::Decision& d) {
  impl_->safety_pub.publish(to_message(t_ns, d));
}

void CycloneMonitorPorts::heartbeat(const MonitorHeartbeat& hb, bool last) {
  antiswing_msg_ComponentStatus s{};
  s.timestamp_sample = static_cast<std::uint64_t>(hb.t_ns);
  s.timestamp = static_cast<std::uint64_t>(hb.t_ns);
  bus::set_text(s.name, "safety_monitor");
  s.rate_hz = hb.rate_hz;
  s.period_mean_s = hb.loop.period_mean_s;
  s.period_max_s = hb.loop.period_max_s;
  s.period_jitter_s = hb.loop.period_jitter_s;
  s.iterations = hb.loop.iterations;
  s.overruns = hb.loop.overruns;
  s.rejected_inputs = hb.rejected_inputs;
  s.health = hb.health;
  dds_write(impl_->heartbeat_writer, &s);
  if (last) dds_wait_for_acks(impl_->heartbeat_writer, DDS_MSECS(500));
}

}  // namespace antiswing::safety_monitor
