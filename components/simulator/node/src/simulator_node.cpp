#include "simulator_node.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "antiswing/bus/text.hpp"
#include "antiswing/bus/topics.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/math/rotation.hpp"

namespace antiswing::sim {

void visit_config(config::Visitor& v, NatNetOutConfig& c) {
  using config::field;
  field(v, "enabled", c.enabled, "send mocap frames as NatNet frame-of-data UDP datagrams");
  field(v, "host", c.host, "destination address; must be loopback (127.0.0.0/8)");
  field(v, "port", c.port,
        {.unit = "", .min = 1, .max = 65535, .description = "destination UDP port (NatNet data port)"});
  v.choice("up_axis", c.up_axis, {"y", "z"}, "Motive's up axis to emulate (Motive default: y)");
  field(v, "rigid_body_id", c.rigid_body_id,
        {.unit = "", .min = 0, .max = 2147483647, .description = "rigid-body id of the vehicle"});
  field(
      v, "command_port", c.command_port,
      {.unit = "", .min = 1, .max = 65535, .description = "command port the server answers on (NatNet default 1510)"});
  v.choice("version", c.version, {"3.0", "3.1", "4.0", "4.1"},
           "NatNet bitstream version of frames and model definitions");
  v.choice(
      "transport", c.transport, {"unicast", "multicast"},
      "unicast: frames to every client that sent NAT_CONNECT (its address, port); multicast: to multicast_group:port");
  field(v, "multicast_group", c.multicast_group, "multicast group of the data channel (Motive default 239.255.42.99)");
  field(v, "rigid_body_name", c.rigid_body_name, "the vehicle's rigid-body name in the model definitions");
}

void visit_config(config::Visitor& v, SimulatorConfig& c) {
  using config::field;
  field(v, "scenario", c.scenario, "scenario file (config/scenarios/*.yaml), relative to base_dir");
  field(v, "base_dir", c.base_dir, "directory relative paths start from (the repository root)");
  field(v, "rate_hz", c.rate_hz, {.unit = "Hz", .min = 10.0, .max = 1000.0, .description = "node loop rate"});
  field(v, "seed", c.seed, {.unit = "", .min = 0, .max = 9.0e18, .description = "random seed, 0: the scenario's"});
  field(v, "max_steps_per_tick", c.max_steps_per_tick,
        {.unit = "", .min = 1, .max = 10000, .description = "RK4 steps per tick at most (real-time catch-up limit)"});
  field(v, "motor_timeout_s", c.motor_timeout_s,
        {.unit = "s", .min = 0.001, .max = 10.0, .description = "age after which the motor command is stale"});
  field(v, "publish_mocap_pose", c.publish_mocap_pose, "also publish mocap/pose on DDS");
  field(v, "natnet", c.natnet, "NatNet emitter");
  field(v, "rotor_pwm", c.rotor_pwm,
        "optional PWM rotor input (docs/mixer.md): rotor commands from a sysfs-shaped PWM directory");
  field(v, "status_period_s", c.status_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "component/status period"});
  field(v, "swing_fifo", c.swing_fifo, "the pot as an evdev input_event stream into a FIFO");
}

void check_loopback(const SimulatorConfig& c, const std::string& origin) {
  const std::string& h = c.natnet.host;
  int a = -1, b = -1, d = -1, e = -1;
  char extra = 0;
  const bool parsed = std::sscanf(h.c_str(), "%d.%d.%d.%d%c", &a, &b, &d, &e, &extra) == 4;
  const auto octet = [](int x) { return x >= 0 && x <= 255; };
  if (!(parsed && a == 127 && octet(b) && octet(d) && octet(e)))
    throw config::ConfigError(origin + ": key 'natnet.host': value '" + h +
                              "': expected a loopback IPv4 address 127.x.x.x");
  const std::string& g = c.natnet.multicast_group;
  const bool group_ok = std::sscanf(g.c_str(), "%d.%d.%d.%d%c", &a, &b, &d, &e, &extra) == 4 && a >= 224 && a <= 239 &&
                        octet(b) && octet(d) && octet(e);
  if (!group_ok)
    throw config::ConfigError(origin + ": key 'natnet.multicast_group': value '" + g +
                              "': expected an IPv4 multicast address 224.0.0.0-239.255.255.255");
}

SimulatorSetup load_simulator_setup(const std::string& config_file, const std::string& repo_root) {
  SimulatorSetup s;
  if (config_file.empty()) {
    config::validate(s.cfg, "<defaults>");
  } else {
    s.cfg = config::load_file<SimulatorConfig>(config_file);
  }
  const std::string origin = config_file.empty() ? std::string("<defaults>") : config_file;
  check_loopback(s.cfg, origin);
  std::filesystem::path base(s.cfg.base_dir);
  if (base.is_relative() && !repo_root.empty()) base = std::filesystem::path(repo_root) / base;
  const auto resolve = [&base](const std::string& p) {
    const std::filesystem::path path(p);
    return path.is_absolute() ? path : base / path;
  };
  s.scenario = config::load_file<Scenario>(resolve(s.cfg.scenario));
  s.params = config::load_file<VehicleParams>(resolve(s.scenario.vehicle));
  if (s.scenario.sim_rate_hz / s.cfg.rate_hz < 1.0)
    throw config::ConfigError(origin + ": key 'rate_hz': value '" + std::to_string(s.cfg.rate_hz) +
                              "': expected at most the scenario's sim_rate_hz");
  return s;
}

namespace {
std::uint64_t derive_run_seed(const SimulatorConfig& c, const Scenario& s) {
  return c.seed != 0 ? static_cast<std::uint64_t>(c.seed) : s.seed;
}
}  // namespace

SimulatorNode::SimulatorNode(bus::Bus& bus, const SimulatorConfig& cfg, const VehicleParams& params,
                             const Scenario& scenario, NatNetSink* sink)
    : cfg_(cfg),
      sim_(params, scenario, derive_run_seed(cfg, scenario)),
      sink_(sink),
      up_(cfg.natnet.up_axis == "z" ? natnet::UpAxis::kZ : natnet::UpAxis::kY),
      motors_(bus.subscriber(bus::topics::kMotors)),
      commands_(bus.subscriber(bus::topics::kSimCommand)),
      imu_pub_(bus.publisher(bus::topics::kImu)),
      swing_pub_(bus.publisher(bus::topics::kSwingRaw)),
      mocap_pub_(bus.publisher(bus::topics::kMocapPose)),
      truth_pub_(bus.publisher(bus::topics::kSimGroundTruth)),
      heartbeat_(bus, "simulator", cfg.rate_hz, cfg.status_period_s) {
  commands_.on_sample([this](const msg::SimCommand& c) { handle_command(c); });
}

std::uint64_t SimulatorNode::stamp(double sim_t) const {
  return static_cast<std::uint64_t>(t0_ns_ + static_cast<std::int64_t>(std::llround(sim_t * 1e9)));
}

std::uint64_t SimulatorNode::rejected_inputs() const {
  return counters_.motor_rejected + counters_.sim_commands_rejected + sim_.plant().counters().commands_rejected;
}

void SimulatorNode::handle_command(const msg::SimCommand& c) {
  ++counters_.sim_commands;
  const auto finite3 = [](const std::array<double, 3>& a) {
    return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
  };
  TimelineEvent e;
  e.t = sim_.scenario_time();
  switch (c.kind()) {
    case msg::SIM_PUSH:
      if (!finite3(c.force_W()) || !std::isfinite(c.duration_s()) || c.duration_s() < 0.0 || c.duration_s() > 60.0) {
        ++counters_.sim_commands_rejected;
        return;
      }
      e.kind = sim::EventKind::kPush;
      e.duration = c.duration_s();
      e.force = c.force_W();
      sim_.add_event(e);
      return;
    case msg::SIM_WIND:
      if (!finite3(c.wind_W())) {
        ++counters_.sim_commands_rejected;
        return;
      }
      e.kind = sim::EventKind::kWind;
      e.wind = c.wind_W();
      e.turbulence_std = 0.0;
      sim_.add_event(e);
      return;
    case msg::SIM_CLASP:
    case msg::SIM_UNCLASP:
      e.kind = c.kind() == msg::SIM_CLASP ? sim::EventKind::kClasp : sim::EventKind::kUnclasp;
      sim_.add_event(e);
      return;
    case msg::SIM_RESET:
      sim_.reset();
      holding_ = true;
      armed_ = false;
      started_ = false;  // re-anchor t0 at the next step
      return;
    default: ++counters_.sim_commands_rejected;
  }
}

void SimulatorNode::apply_motor_command(const msg::MotorCommand& m, std::int64_t t_ns) {
  ++counters_.motor_commands;
  const Vector4d w(m.omega()[0], m.omega()[1], m.omega()[2], m.omega()[3]);
  if (!w.allFinite()) {
    ++counters_.motor_rejected;
    return;
  }
  armed_ = m.armed();
  omega_cmd_ = armed_ ? w : Vector4d::Zero();  // disarmed: rotors to idle (no ground model)
  last_motor_ns_ = t_ns;
}

void SimulatorNode::step(std::int64_t t_ns, const runtime::LoopStats& stats) {
  if (cfg_.natnet.enabled && sink_ != nullptr) sink_->poll(t_ns);  // NatNet command channel
  // Motor commands: the newest one counts; non-finite ones are rejected.
  if (rotor_input_ != nullptr) {
    if (const auto m = rotor_input_->read(t_ns)) apply_motor_command(*m, t_ns);
  } else {
    motors_.on_sample([this, t_ns](const msg::MotorCommand& m) { apply_motor_command(m, t_ns); });
    motors_.poll();
  }
  if (!started_) {
    started_ = true;
    t0_ns_ = t_ns;
  }
  commands_.poll();
  if (!started_) {  // a reset in the commands just polled
    started_ = true;
    t0_ns_ = t_ns;
  }
  if (holding_ && armed_) holding_ = false;
  const bool stale = !holding_ && (t_ns - last_motor_ns_) > static_cast<std::int64_t>(cfg_.motor_timeout_s * 1e9);
  if (stale) ++counters_.stale_ticks;

  // Real-time pacing: step until simulated time reaches the elapsed runtime time.
  const double target = static_cast<double>(t_ns - t0_ns_) * 1e-9;
  std::int64_t steps = 0;
  while (sim_.time() + 0.5 * sim_.dt() <= target) {
    if (steps >= cfg_.max_steps_per_tick) {
      const double behind = (target - sim_.time()) / sim_.dt();
      counters_.lag_steps += static_cast<std::uint64_t>(std::max(0.0, std::floor(behind)));
      t0_ns_ += static_cast<std::int64_t>(std::llround(std::floor(behind) * sim_.dt() * 1e9));  // drop the backlog
      break;
    }
    if (holding_) {
      sim_.step_held();
    } else {
      sim_.step(omega_cmd_);
    }
    ++steps;
    publish_samples(t_ns);
  }

  msg::SimGroundTruth gt;
  gt.timestamp_sample(stamp(sim_.time()));
  gt.timestamp(static_cast<std::uint64_t>(t_ns));
  const State8& s = sim_.truth();
  for (std::size_t i = 0; i < 8; ++i) {
    gt.q()[i] = s.q[static_cast<int>(i)];
    gt.qd()[i] = s.qd[static_cast<int>(i)];
  }
  for (std::size_t i = 0; i < 4; ++i) gt.omega()[i] = sim_.plant().rotor_speeds()[static_cast<int>(i)];
  gt.payload_attached(sim_.plant().payload_attached());
  truth_pub_.publish(gt);

  const auto& pc = sim_.plant().counters();
  const bool degraded = stale || pc.states_rejected > 0 || counters_.lag_steps > 0;
  heartbeat_.update(t_ns, stats, degraded ? runtime::Health::kDegraded : runtime::Health::kOk, rejected_inputs());
}

void SimulatorNode::publish_samples(std::int64_t now_ns) {
  const auto now = static_cast<std::uint64_t>(now_ns);
  if (const auto& m = sim_.imu()) {
    msg::ImuSample out;
    out.timestamp_sample(stamp(m->t_sample));
    out.timestamp(now);
    for (std::size_t i = 0; i < 3; ++i) {
      out.gyro_B()[i] = m->gyro_B[static_cast<int>(i)];
      out.accel_B()[i] = m->accel_B[static_cast<int>(i)];
    }
    out.valid(true);
    imu_pub_.publish(out);
  }
  if (const auto& m = sim_.swing()) {
    msg::SwingRaw out;
    out.timestamp_sample(stamp(m->t_sample));
    out.timestamp(now);
    out.adc_x(m->counts[0]);
    out.adc_y(m->counts[1]);
    swing_pub_.publish(out);
    if (swing_sink_ != nullptr)
      swing_sink_->write(static_cast<std::int64_t>(stamp(m->t_sample)), m->counts[0], m->counts[1]);
  }
  if (const auto& m = sim_.mocap()) {
    const double mean_error = sim_.scenario().sensors.mocap.position_noise_std;
    if (cfg_.publish_mocap_pose) {
      msg::MocapPose out;
      out.timestamp_sample(stamp(m->t_sample));
      out.timestamp(now);
      out.frame_number(static_cast<std::uint32_t>(m->frame));
      out.rigid_body_id(static_cast<std::uint32_t>(cfg_.natnet.rigid_body_id));
      for (std::size_t i = 0; i < 3; ++i) out.p_WB()[i] = m->p_WB[static_cast<int>(i)];
      out.q_WB() = {m->q_WB.w(), m->q_WB.x(), m->q_WB.y(), m->q_WB.z()};
      out.mean_marker_error(mean_error);
      out.tracking_valid(m->tracking_valid);
      mocap_pub_.publish(out);
    }
    if (cfg_.natnet.enabled && sink_ != nullptr) {
      natnet::FrameOfData f;
      f.frame_number = static_cast<std::int32_t>(m->frame & 0x7fffffff);
      natnet::RigidBody rb;
      rb.id = static_cast<std::int32_t>(cfg_.natnet.rigid_body_id);
      if (m->tracking_valid) {
        rb.position = natnet::position_from_world(m->p_WB, up_);
        rb.orientation = natnet::orientation_from_world(m->q_WB, up_);
        rb.mean_error = static_cast<float>(mean_error);
        rb.params = natnet::kRigidBodyTrackingValid;
      } else {
        rb.params = 0;  // Motive: body not tracked this frame
      }
      f.rigid_bodies = {rb};
      f.timestamp = m->t_sample;
      // Ticks are the runtime clock's ns (CLOCK_MONOTONIC in the process): the bridge gets
      // the capture time and the latency (transmit - mid-exposure) from them.
      f.camera_mid_exposure_ticks = stamp(m->t_sample);
      f.camera_data_received_ticks = stamp(m->t_sample);
      f.transmit_ticks = now;
      const auto bytes = natnet::encode_frame(f, sink_->version());
      sink_->send(bytes);
      ++counters_.natnet_frames;
    }
  }
}

void SimulatorNode::stop(std::int64_t t_ns, const runtime::LoopStats& stats) {
  heartbeat_.publish_stopping(t_ns, stats, rejected_inputs());
}

}  // namespace antiswing::sim
