#include "antiswing/lockstep/lockstep.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "antiswing/bus/text.hpp"
#include "antiswing/bus/topics.hpp"
#include "antiswing/evdev/event_stream.hpp"
#include "antiswing/evdev/input_event.hpp"
#include "antiswing/pwm/memory_pwm.hpp"
#include "antiswing/safety_monitor/bus_ports.hpp"
#include "antiswing/udp/datagram_port.hpp"
#include "pwm_rotor_input.hpp"
#include "swing_fifo.hpp"
#include "udp_sink.hpp"

namespace antiswing::lockstep {
namespace {

std::uint32_t ipv4(const std::string& s, const std::string& what) {
  const auto a = udp::parse_ipv4(s);
  if (!a) throw std::invalid_argument("lockstep: " + what + " '" + s + "' is not an IPv4 address");
  return *a;
}

/// The simulator's pot samples as input_event frames into the swing sensor's in-memory
/// stream: the bytes the FIFO would carry (swing_fifo.cpp).
class MemorySwingSink final : public sim::SwingEventSink {
 public:
  explicit MemorySwingSink(evdev::MemoryEventStream& s) : stream_(s) {}
  void write(std::int64_t t_ns, std::int32_t x, std::int32_t y) override {
    const evdev::InputEvent f[3] = {{t_ns, evdev::kEvAbs, evdev::kAbsX, x},
                                    {t_ns, evdev::kEvAbs, evdev::kAbsY, y},
                                    {t_ns, evdev::kEvSyn, evdev::kSynReport, 0}};
    stream_.push(f);
  }

 private:
  evdev::MemoryEventStream& stream_;
};

}  // namespace

GraphSetup load_graph_setup(const std::filesystem::path& root, const std::string& graph_file) {
  GraphSetup s;
  s.file = (root / graph_file).string();
  s.graph = launch::load_graph(s.file);
  launch::check_graph(s.graph, s.file, {});
  s.order = launch::start_order(s.graph, s.file);
  const std::string repo = root.string();
  for (const auto& c : s.graph.components) {
    const std::string cfg = c.config.empty() ? std::string() : (root / c.config).string();
    auto once = [&](bool present) {
      if (present)
        throw std::invalid_argument("lockstep: " + s.file + ": a second component of kind '" + c.kind + "' (" + c.name +
                                    "): the lockstep runner composes one per kind");
    };
    if (c.kind == "simulator") {
      once(s.simulator.has_value());
      s.simulator = sim::load_simulator_setup(cfg, repo);
    } else if (c.kind == "mocap_bridge") {
      once(s.mocap_bridge.has_value());
      s.mocap_bridge = mocap_bridge_node::load_mocap_bridge_config(cfg);
    } else if (c.kind == "swing_sensor") {
      once(s.swing_sensor.has_value());
      s.swing_sensor = swing_node::load_swing_sensor_config(cfg);
    } else if (c.kind == "estimator") {
      once(s.estimator.has_value());
      s.estimator = estimator_node::load_estimator_config(cfg);
    } else if (c.kind == "controller") {
      once(s.controller.has_value());
      s.controller = controller_node::load_controller_setup(cfg, repo);
    } else if (c.kind == "mixer") {
      once(s.mixer.has_value());
      s.mixer = mixer_node::load_mixer_setup(cfg, repo);
    } else if (c.kind == "safety_monitor") {
      once(s.safety_monitor.has_value());
      s.safety_monitor = safety_monitor::load_safety_monitor_config(cfg);
    } else {
      throw std::invalid_argument("lockstep: " + s.file + ": component '" + c.name + "' of kind '" + c.kind +
                                  "' has no in-memory twin in the lockstep runner (docs/graph.md)");
    }
  }
  return s;
}

struct LockstepGraph::Entry {
  std::string name;
  std::int64_t period_ns = 0;  // nominal, for the loop statistics
  double rate_hz = 0.0;
  std::uint64_t k = 0;  // ticks done
  std::int64_t next_ns = 0;
  bool active = true;
  std::function<void(std::int64_t, const runtime::LoopStats&)> step;
};

/// The in-memory twins of the hardware ports.
struct LockstepGraph::Ports {
  udp::MemoryNetwork net;
  std::unique_ptr<udp::DatagramPort> server_command, server_data, bridge_command, bridge_data;
  std::unique_ptr<sim::NatNetServer> natnet;
  evdev::MemoryEventStream pot{"lockstep pot"};
  std::unique_ptr<MemorySwingSink> pot_sink;
  pwm::MemoryPwm pwm;
  std::unique_ptr<sim::PwmRotorInput> rotor_in;
  std::unique_ptr<safety_monitor::BusMonitorPorts> monitor;
};

LockstepGraph::LockstepGraph(const GraphSetup& setup, const OperatorOptions& op, std::int64_t t_start_ns)
    : bus_(std::make_unique<bus::MemoryBus>()),
      ports_(std::make_unique<Ports>()),
      op_(op),
      t_start_ns_(t_start_ns),
      now_ns_(t_start_ns) {
  for (const auto& l : setup.graph.latencies)
    bus_->set_latency(l.topic, static_cast<std::int64_t>(std::llround(l.latency_s * 1e9)));
  auto& P = *ports_;
  // Construction as in each main.cpp, with the in-memory ports.
  if (setup.simulator) {
    const auto& s = *setup.simulator;
    sim::NatNetSink* sink = nullptr;
    if (s.cfg.natnet.enabled) {
      const std::uint32_t host = ipv4(s.cfg.natnet.host, "natnet.host");
      P.server_command = P.net.open({host, static_cast<std::uint16_t>(s.cfg.natnet.command_port)});
      P.server_data = P.net.open({host, 0});
      P.natnet = std::make_unique<sim::NatNetServer>(s.cfg.natnet, *P.server_command, *P.server_data);
      sink = P.natnet.get();
    }
    simulator_ = std::make_unique<sim::SimulatorNode>(*bus_, s.cfg, s.params, s.scenario, sink);
    if (!s.cfg.swing_fifo.path.empty()) {
      P.pot_sink = std::make_unique<MemorySwingSink>(P.pot);
      simulator_->set_swing_sink(P.pot_sink.get());
    }
    if (s.cfg.rotor_pwm.enabled) {
      P.rotor_in = std::make_unique<sim::PwmRotorInput>(P.pwm, s.params.esc, s.params.omega_max);
      simulator_->set_rotor_input(P.rotor_in.get());
    }
  }
  if (setup.mocap_bridge) {
    const auto& c = *setup.mocap_bridge;
    const std::uint32_t local = ipv4(c.local_address, "local_address");
    P.bridge_command = P.net.open({local, 0});
    if (c.transport == "multicast") {
      P.bridge_data = P.net.open({local, static_cast<std::uint16_t>(c.data_port)}, ipv4(c.multicast_group, "group"));
    } else {
      P.bridge_data = P.net.open({local, static_cast<std::uint16_t>(c.data_port)});
    }
    mocap_bridge_ = std::make_unique<mocap_bridge_node::MocapBridgeNode>(*bus_, c, *P.bridge_command, *P.bridge_data);
  }
  if (setup.swing_sensor) {
    const auto& c = *setup.swing_sensor;
    swing_sensor_ = std::make_unique<swing_node::SwingSensorNode>(*bus_, c, c.source == "evdev" ? &P.pot : nullptr);
  }
  if (setup.estimator) estimator_ = std::make_unique<estimator_node::EstimatorNode>(*bus_, *setup.estimator);
  if (setup.controller) {
    controller_ =
        std::make_unique<controller_node::ControllerNode>(*bus_, setup.controller->cfg, setup.controller->gains);
  }
  if (setup.mixer) {
    const auto& m = *setup.mixer;
    mixer_ = std::make_unique<mixer_node::MixerNode>(*bus_, m.cfg, m.vehicle, m.cfg.output != "dds" ? &P.pwm : nullptr);
  }
  if (setup.safety_monitor) {
    P.monitor = std::make_unique<safety_monitor::BusMonitorPorts>(*bus_);
    safety_monitor_ = std::make_unique<safety_monitor::SafetyMonitorNode>(*P.monitor, *setup.safety_monitor);
  }
  // The schedule, in start order.
  for (std::size_t i : setup.order) {
    const auto& c = setup.graph.components[i];
    if (c.kind == "simulator") {
      add_entry(c.name, setup.simulator->cfg.rate_hz,
                [this](std::int64_t t, const auto& st) { simulator_->step(t, st); });
    } else if (c.kind == "mocap_bridge") {
      add_entry(c.name, setup.mocap_bridge->rate_hz,
                [this](std::int64_t t, const auto& st) { mocap_bridge_->step(t, st); });
    } else if (c.kind == "swing_sensor") {
      add_entry(c.name, setup.swing_sensor->rate_hz,
                [this](std::int64_t t, const auto& st) { swing_sensor_->step(t, st); });
    } else if (c.kind == "estimator") {
      add_entry(c.name, setup.estimator->rate_hz, [this](std::int64_t t, const auto& st) { estimator_->step(t, st); });
    } else if (c.kind == "controller") {
      add_entry(c.name, setup.controller->cfg.rate_hz,
                [this](std::int64_t t, const auto& st) { controller_->step(t, st); });
    } else if (c.kind == "mixer") {
      add_entry(c.name, setup.mixer->cfg.rate_hz, [this](std::int64_t t, const auto& st) { mixer_->step(t, st); });
    } else if (c.kind == "safety_monitor") {
      add_entry(c.name, setup.safety_monitor->rate_hz,
                [this](std::int64_t t, const auto& st) { safety_monitor_->step(t, st); });
    }
  }
  safety_sub_ = std::make_unique<bus::Subscriber<msg::SafetyStatus>>(bus_->subscriber(bus::topics::kSafetyStatus));
  mixer_sub_ = std::make_unique<bus::Subscriber<msg::MixerStatus>>(bus_->subscriber(bus::topics::kMixerStatus));
  arming_pub_ = std::make_unique<bus::Publisher<msg::ArmingCommand>>(bus_->publisher(bus::topics::kArming));
  if (op_.setpoint)
    setpoint_pub_ = std::make_unique<bus::Publisher<msg::Setpoint>>(bus_->publisher(bus::topics::kSetpoint));
  add_entry("operator", op_.rate_hz, [this](std::int64_t t, const auto& /*st*/) { operator_step(t); });
}

LockstepGraph::~LockstepGraph() = default;

void LockstepGraph::add_entry(const std::string& name, double rate_hz,
                              std::function<void(std::int64_t, const runtime::LoopStats&)> f) {
  if (!(rate_hz > 0.0)) throw std::invalid_argument("lockstep: " + name + ": rate_hz must be > 0");
  Entry e;
  e.name = name;
  e.rate_hz = rate_hz;
  e.period_ns = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
  e.next_ns = t_start_ns_;
  e.step = std::move(f);
  entries_.push_back(std::move(e));
}

std::int64_t LockstepGraph::step() {
  std::int64_t t = std::numeric_limits<std::int64_t>::max();
  for (const auto& e : entries_)
    if (e.active && e.next_ns < t) t = e.next_ns;
  if (t == std::numeric_limits<std::int64_t>::max()) throw std::logic_error("lockstep: nothing left to step");
  now_ns_ = t;
  bus_->set_now(t);
  for (auto& e : entries_) {
    if (!e.active || e.next_ns != t) continue;
    ++e.k;
    runtime::LoopStats st;
    st.iterations = e.k;
    if (e.k > 1) {
      const double p = static_cast<double>(e.period_ns) * 1e-9;
      st.period_mean_s = st.period_min_s = st.period_max_s = p;
    }
    e.step(t, st);
    e.next_ns = t_start_ns_ + static_cast<std::int64_t>(std::llround(static_cast<double>(e.k) * 1e9 / e.rate_hz));
  }
  return t;
}

void LockstepGraph::run_until(std::int64_t t_ns) {
  for (;;) {
    std::int64_t next = std::numeric_limits<std::int64_t>::max();
    for (const auto& e : entries_)
      if (e.active && e.next_ns < next) next = e.next_ns;
    if (next > t_ns) return;
    step();
  }
}

void LockstepGraph::stop_component(const std::string& name) {
  for (auto& e : entries_) {
    if (e.name == name) {
      e.active = false;
      return;
    }
  }
  throw std::invalid_argument("lockstep: no component '" + name + "'");
}

void LockstepGraph::operator_step(std::int64_t t_ns) {
  safety_sub_->poll();
  mixer_sub_->poll();
  if (safety_sub_->has_sample()) {
    safety_state_ = safety_sub_->latest().state();
    if (*safety_state_ >= msg::SAFETY_FAILSAFE) safety_alarm_ = bus::get_text(safety_sub_->latest().reason());
  }
  if (mixer_sub_->has_sample()) mixer_state_ = mixer_sub_->latest().state();
  const auto now = static_cast<std::uint64_t>(t_ns);
  if (setpoint_pub_) {
    msg::Setpoint sp;
    sp.timestamp_sample(now);
    sp.timestamp(now);
    sp.p_WB() = {op_.setpoint->p_WB.x(), op_.setpoint->p_WB.y(), op_.setpoint->p_WB.z()};
    sp.psi(op_.setpoint->psi);
    setpoint_pub_->publish(sp);
  }
  if (!armed_at_ns_ && mixer_state_ == msg::MIXER_ARMED) armed_at_ns_ = t_ns;
  if (armed_at_ns_ && failsafe_reason_.empty() &&
      (mixer_state_ == msg::MIXER_FAILSAFE || mixer_state_ == msg::MIXER_KILLED)) {
    failsafe_reason_ = "mixer " + std::string(mixer_state_ == msg::MIXER_FAILSAFE ? "FAILSAFE" : "KILLED") + " (" +
                       std::string(bus::get_text(mixer_sub_->latest().reason())) + ")";
    if (!safety_alarm_.empty()) failsafe_reason_ += "; last safety alarm: " + safety_alarm_;
  }
  if (!op_.arm || armed_at_ns_ || safety_state_ != msg::SAFETY_NOMINAL) return;
  if (last_arm_ns_ && t_ns - *last_arm_ns_ < static_cast<std::int64_t>(std::llround(op_.arm_retry_s * 1e9))) return;
  msg::ArmingCommand a;
  a.timestamp_sample(now);
  a.timestamp(now);
  a.command_id(++command_id_);
  a.kind(msg::ARM_ARM);
  bus::set_text(a.source(), "lockstep operator");
  arming_pub_->publish(a);
  last_arm_ns_ = t_ns;
}

}  // namespace antiswing::lockstep
