#include "antiswing/safety_monitor/bus_ports.hpp"

#include <string>

#include "antiswing/bus/text.hpp"
#include "antiswing/bus/topics.hpp"

namespace antiswing::safety_monitor {

using safety::WatchedTopic;

struct BusMonitorPorts::Impl {
  explicit Impl(bus::Bus& b)
      : pose(b.subscriber(bus::topics::kMocapPose)),
        imu(b.subscriber(bus::topics::kImu)),
        swing(b.subscriber(bus::topics::kSwing)),
        state(b.subscriber(bus::topics::kVehicleState)),
        setpoint(b.subscriber(bus::topics::kSetpoint)),
        wrench(b.subscriber(bus::topics::kControlWrench)),
        motors(b.subscriber(bus::topics::kMotors)),
        allocation(b.subscriber(bus::topics::kAllocation)),
        component(b.subscriber(bus::topics::kComponentStatus)),
        mixer(b.subscriber(bus::topics::kMixerStatus)),
        safety_pub(b.publisher(bus::topics::kSafetyStatus)),
        heartbeat_pub(b.publisher(bus::topics::kComponentStatus)) {}
  bus::Subscriber<msg::MocapPose> pose;
  bus::Subscriber<msg::ImuSample> imu;
  bus::Subscriber<msg::SwingState> swing;
  bus::Subscriber<msg::VehicleState> state;
  bus::Subscriber<msg::Setpoint> setpoint;
  bus::Subscriber<msg::ControlWrench> wrench;
  bus::Subscriber<msg::MotorCommand> motors;
  bus::Subscriber<msg::AllocationStatus> allocation;
  bus::Subscriber<msg::ComponentStatus> component;
  bus::Subscriber<msg::MixerStatus> mixer;
  bus::Publisher<msg::SafetyStatus> safety_pub;
  bus::Publisher<msg::ComponentStatus> heartbeat_pub;
};

BusMonitorPorts::BusMonitorPorts(bus::Bus& bus) : impl_(std::make_unique<Impl>(bus)) {}
BusMonitorPorts::~BusMonitorPorts() = default;

void BusMonitorPorts::read(MonitorInputs& in) {
  auto& m = *impl_;
  m.pose.on_sample([&in](const msg::MocapPose& s) {
    in.poses.push_back({s.timestamp_sample(), s.p_WB(), s.q_WB(), s.mean_marker_error(), s.tracking_valid()});
  });
  m.pose.poll();
  m.imu.on_sample([&in](const msg::ImuSample& s) {
    const auto& g = s.gyro_B();
    const auto& a = s.accel_B();
    in.generic.push_back({WatchedTopic::kImu, {s.timestamp_sample(), {g[0], g[1], g[2], a[0], a[1], a[2]}}});
  });
  m.imu.poll();
  m.swing.on_sample([&in](const msg::SwingState& s) {
    in.swings.push_back(
        {s.timestamp_sample(), s.alpha_x(), s.alpha_y(), s.alpha_x_rate(), s.alpha_y_rate(), s.valid()});
  });
  m.swing.poll();
  m.state.on_sample([&in](const msg::VehicleState& s) {
    in.states.push_back({s.timestamp_sample(), s.q(), s.qd(), s.pose_valid(), s.swing_valid(), s.valid()});
  });
  m.state.poll();
  m.setpoint.on_sample([&in](const msg::Setpoint& s) {
    in.setpoints.push_back({s.timestamp_sample(), s.p_WB(), s.psi()});
  });
  m.setpoint.poll();
  m.wrench.on_sample([&in](const msg::ControlWrench& s) {
    const auto& t = s.tau_B();
    in.generic.push_back({WatchedTopic::kControlWrench, {s.timestamp_sample(), {s.u1(), t[0], t[1], t[2]}}});
  });
  m.wrench.poll();
  m.motors.on_sample([&in](const msg::MotorCommand& s) {
    const auto& w = s.omega();
    in.generic.push_back({WatchedTopic::kMotors, {s.timestamp_sample(), {w[0], w[1], w[2], w[3]}}});
  });
  m.motors.poll();
  m.allocation.on_sample([&in](const msg::AllocationStatus& s) {
    in.allocations.push_back({s.timestamp_sample(), s.unallocated(), s.saturated()});
  });
  m.allocation.poll();
  m.component.on_sample([&in](const msg::ComponentStatus& s) {
    in.heartbeats.push_back({s.timestamp_sample(),
                             std::string(bus::get_text(s.name())),
                             s.health(),
                             {s.rate_hz(), s.period_mean_s(), s.period_max_s(), s.period_jitter_s()}});
  });
  m.component.poll();
  m.mixer.on_sample([&in](const msg::MixerStatus& s) { in.mixers.push_back({s.timestamp_sample(), s.state()}); });
  m.mixer.poll();
}

void BusMonitorPorts::publish(std::int64_t t_ns, const safety::Decision& d) {
  msg::SafetyStatus s;
  s.timestamp_sample(static_cast<std::uint64_t>(t_ns));
  s.timestamp(static_cast<std::uint64_t>(t_ns));
  s.state(static_cast<std::uint8_t>(d.state));
  s.previous_state(static_cast<std::uint8_t>(d.previous));
  s.violated_rules(d.violated);
  s.cause_rules(d.cause);
  s.worst_rule(d.worst_rule);
  s.worst_value(d.worst_value);
  s.worst_limit(d.worst_limit);
  s.transitions(d.transitions);
  s.non_finite_samples(d.non_finite_samples);
  bus::set_text(s.reason(), d.reason);
  impl_->safety_pub.publish(s);
}

void BusMonitorPorts::heartbeat(const MonitorHeartbeat& hb, bool /*last*/) {
  msg::ComponentStatus s;
  s.timestamp_sample(static_cast<std::uint64_t>(hb.t_ns));
  s.timestamp(static_cast<std::uint64_t>(hb.t_ns));
  bus::set_text(s.name(), "safety_monitor");
  s.rate_hz(hb.rate_hz);
  s.period_mean_s(hb.loop.period_mean_s);
  s.period_max_s(hb.loop.period_max_s);
  s.period_jitter_s(hb.loop.period_jitter_s);
  s.iterations(hb.loop.iterations);
  s.overruns(hb.loop.overruns);
  s.rejected_inputs(hb.rejected_inputs);
  s.health(hb.health);
  impl_->heartbeat_pub.publish(s);
}

}  // namespace antiswing::safety_monitor
