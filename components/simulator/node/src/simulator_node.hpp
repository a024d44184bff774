#pragma once
/// The antiswing-simulator node: a thin adapter around antiswing::sim::Simulation.
///
/// Each step(t_ns) (called by the fixed-rate loop with the runtime clock's time):
///  - takes actuators/motors (rotor speeds, rad/s; non-finite -> rejected, counted) and
///    sim/command (push, wind, clasp, unclasp, reset);
///  - advances the plant until its simulated time reaches the wall time elapsed since the
///    first step (real-time pacing; at most `max_steps_per_tick` RK4 steps per call, the
///    rest is counted as lag) -- until the first armed motor command arrives the plant is
///    held at its initial state (a vehicle on a test stand), so the graph can start in any order;
///  - publishes sensors/imu, payload/swing_raw, optionally mocap/pose, sim/ground_truth and
///    component/status, and sends every mocap frame as a NatNet frame of data to `sink`.
/// Stamps: t0_ns (the first step's time) + simulated time, in the runtime clock's ns.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "antiswing/bus/bus.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/natnet/natnet.hpp"
#include "antiswing/runtime/heartbeat.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/simulator/simulation.hpp"
#include "pwm_rotor_input.hpp"
#include "swing_fifo.hpp"

namespace antiswing::sim {

struct NatNetOutConfig {
  bool enabled = true;
  std::string host = "127.0.0.1";  ///< must be a loopback address (127.0.0.0/8): the sockets bind here
  std::int64_t port = 1511;        ///< NatNet's default data port (clients receive frames on it)
  std::string up_axis = "y";       ///< "y" (Motive default) or "z"
  std::int64_t rigid_body_id = 1;
  std::int64_t command_port = 1510;   ///< the server's command port
  std::string version = "3.1";        ///< bitstream version: 3.0, 3.1, 4.0, 4.1
  std::string transport = "unicast";  ///< "unicast" (to connected clients) or "multicast"
  std::string multicast_group = "239.255.42.99";
  std::string rigid_body_name = "quad";  ///< name in the model definitions
};
void visit_config(config::Visitor& v, NatNetOutConfig& c);

/// config/simulator.yaml
struct SimulatorConfig {
  std::string scenario = "config/scenarios/hover_push_wind.yaml";  ///< scenario file
  std::string base_dir = ".";            ///< relative paths (scenario, its vehicle file) start here
  double rate_hz = 250.0;                ///< node loop rate, Hz (the plant steps at the scenario rate)
  std::int64_t seed = 0;                 ///< 0: the scenario's seed
  std::int64_t max_steps_per_tick = 40;  ///< RK4 steps per tick at most (catch-up limit)
  double motor_timeout_s = 0.1;          ///< motor commands older than this count as stale, s
  bool publish_mocap_pose = false;       ///< also publish mocap/pose on DDS
  NatNetOutConfig natnet;
  PwmInConfig rotor_pwm;         ///< optional PWM rotor input instead of actuators/motors
  double status_period_s = 1.0;  ///< component/status period, s
  SwingFifoConfig swing_fifo;    ///< pot readings as input_event frames into a FIFO (swing_fifo.hpp)
};
void visit_config(config::Visitor& v, SimulatorConfig& c);

/// Throws config::ConfigError when natnet.host is not a loopback address.
void check_loopback(const SimulatorConfig& c, const std::string& origin);

/// What both runners construct a SimulatorNode from (the process main and the lockstep
/// runner): the node config, the scenario it names and the scenario's vehicle file.
struct SimulatorSetup {
  SimulatorConfig cfg;
  Scenario scenario;
  VehicleParams params;
};
/// Loads `config_file` (empty: the defaults), checks it (check_loopback, rate_hz at most the
/// scenario's sim_rate_hz), then the scenario and its vehicle file, relative to cfg.base_dir
/// (itself relative to `repo_root` when that is not empty). Throws config::ConfigError.
SimulatorSetup load_simulator_setup(const std::string& config_file, const std::string& repo_root = {});

/// Where NatNet datagrams go (UDP in the process, a recorder in tests).
class NatNetSink {
 public:
  virtual ~NatNetSink() = default;
  virtual void send(std::span<const std::uint8_t> datagram) = 0;
  /// Answers the command channel (a NatNet server); called once per step.
  virtual void poll(std::int64_t /*t_ns*/) {}
  /// Bitstream version of the frames.
  virtual natnet::Version version() const { return natnet::kV31; }
};

/// Counters the node reports.
struct SimulatorNodeCounters {
  std::uint64_t motor_commands = 0;
  std::uint64_t motor_rejected = 0;  ///< non-finite omega
  std::uint64_t sim_commands = 0;
  std::uint64_t sim_commands_rejected = 0;  ///< unknown kind or non-finite fields
  std::uint64_t lag_steps = 0;              ///< RK4 steps skipped by the catch-up limit
  std::uint64_t natnet_frames = 0;
  std::uint64_t stale_ticks = 0;  ///< ticks running on a stale motor command
};

class SimulatorNode {
 public:
  SimulatorNode(bus::Bus& bus, const SimulatorConfig& cfg, const VehicleParams& params, const Scenario& scenario,
                NatNetSink* sink);
  /// One loop tick at runtime-clock time t_ns.
  void step(std::int64_t t_ns, const runtime::LoopStats& stats = {});
  /// Final STOPPING heartbeat.
  void stop(std::int64_t t_ns, const runtime::LoopStats& stats);

  const Simulation& simulation() const { return sim_; }
  const SimulatorNodeCounters& counters() const { return counters_; }
  /// Reads rotor commands from `in` instead of actuators/motors (nullptr: the topic again).
  void set_rotor_input(PwmRotorInput* in) { rotor_input_ = in; }
  /// True while the plant waits for the first armed motor command.
  bool holding() const { return holding_; }
  /// Also hands every pot sample to `sink` (the FIFO writer of swing_fifo.path); nullptr: off.
  void set_swing_sink(SwingEventSink* sink) { swing_sink_ = sink; }

 private:
  void handle_command(const msg::SimCommand& c);
  void apply_motor_command(const msg::MotorCommand& m, std::int64_t t_ns);
  void publish_samples(std::int64_t now_ns);
  std::uint64_t stamp(double sim_t) const;  // ns
  std::uint64_t rejected_inputs() const;

  SimulatorConfig cfg_;
  Simulation sim_;
  NatNetSink* sink_;
  SwingEventSink* swing_sink_ = nullptr;
  natnet::UpAxis up_;
  bus::Subscriber<msg::MotorCommand> motors_;
  bus::Subscriber<msg::SimCommand> commands_;
  bus::Publisher<msg::ImuSample> imu_pub_;
  bus::Publisher<msg::SwingRaw> swing_pub_;
  bus::Publisher<msg::MocapPose> mocap_pub_;
  bus::Publisher<msg::SimGroundTruth> truth_pub_;
  runtime::Heartbeat heartbeat_;
  SimulatorNodeCounters counters_;
  PwmRotorInput* rotor_input_ = nullptr;
  Vector4d omega_cmd_ = Vector4d::Zero();  // rad/s
  bool armed_ = false;
  bool holding_ = true;
  bool started_ = false;
  std::int64_t t0_ns_ = 0;          // ns, runtime time of simulated t = 0
  std::int64_t last_motor_ns_ = 0;  // ns
};

}  // namespace antiswing::sim
