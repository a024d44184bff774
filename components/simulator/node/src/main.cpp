// antiswing-simulator: the plant of the graph in real time. Loads config/simulator.yaml,
// the scenario and its vehicle file; consumes actuators/motors and sim/command; publishes
// sensors/imu, payload/swing_raw, (mocap/pose), sim/ground_truth, component/status; sends
// mocap as NatNet frames over loopback UDP. See docs/simulator.md.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/filesystem.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"
#include "simulator_node.hpp"
#include "udp_sink.hpp"

int main(int argc, char** argv) {
  namespace rt = antiswing::runtime;
  namespace sim = antiswing::sim;
  rt::CommonArgs args;
  double max_duration_s = 0.0;
  CLI::App app{"antiswing-simulator: the 8-DoF quadrotor + payload plant in real time"};
  rt::add_common_options(app, args);
  rt::add_config_docs_flag<sim::SimulatorConfig>(app);
  app.add_option("--max-duration", max_duration_s, "stop after this many seconds of wall time (0: until SIGTERM)")
      ->check(CLI::Range(0.0, 1e6));
  return rt::run_main("simulator", app, argc, argv, [&] {
    const sim::SimulatorSetup setup = sim::load_simulator_setup(args.config);
    const auto& cfg = setup.cfg;
    const auto& scenario = setup.scenario;
    const auto& params = setup.params;
    antiswing::bus::FastDdsBus bus(args.domain, "simulator");
    sim::NatNetUdp natnet_udp;
    if (cfg.natnet.enabled) natnet_udp = sim::open_natnet_udp(cfg.natnet);
    sim::SimulatorNode node(bus, cfg, params, scenario, natnet_udp.server.get());
    std::unique_ptr<sim::SwingFifoWriter> swing_fifo;
    if (!cfg.swing_fifo.path.empty()) {
      swing_fifo = std::make_unique<sim::SwingFifoWriter>(cfg.swing_fifo.path);
      node.set_swing_sink(swing_fifo.get());
      if (const auto w = rt::emulation_path_warning("swing_fifo.path", cfg.swing_fifo.path)) spdlog::warn("{}", *w);
    }
    std::unique_ptr<antiswing::pwm::SysfsPwmInput> pwm_in;
    std::unique_ptr<sim::PwmRotorInput> rotor_in;
    if (cfg.rotor_pwm.enabled) {  // docs/mixer.md, "PWM in simulation"
      try {
        pwm_in = std::make_unique<antiswing::pwm::SysfsPwmInput>(cfg.rotor_pwm.pwm);
      } catch (const std::invalid_argument& e) {
        throw antiswing::config::ConfigError(args.config + ": key 'rotor_pwm.pwm.channels': value '<list>': expected " +
                                             e.what());
      }
      rotor_in = std::make_unique<sim::PwmRotorInput>(*pwm_in, params.esc, params.omega_max);
      node.set_rotor_input(rotor_in.get());
      spdlog::info("rotor commands from PWM directory {}/pwmchip{}", cfg.rotor_pwm.pwm.root, cfg.rotor_pwm.pwm.chip);
      if (const auto w = rt::emulation_path_warning("rotor_pwm.pwm.root", cfg.rotor_pwm.pwm.root))
        spdlog::warn("{}", *w);
    }
    rt::WallClock clock;
    rt::FixedRateLoop loop(clock, cfg.rate_hz);
    const std::int64_t t_start = clock.now_ns();
    spdlog::info(
        "scenario '{}' at {} Hz (loop {} Hz), NatNet {} server on {}:{} ({} to port {}, '{}' id {}, {}-up), "
        "domain {}",
        scenario.name, scenario.sim_rate_hz, cfg.rate_hz, cfg.natnet.version, cfg.natnet.host, cfg.natnet.command_port,
        cfg.natnet.transport, cfg.natnet.port, cfg.natnet.rigid_body_name, cfg.natnet.rigid_body_id, cfg.natnet.up_axis,
        args.domain);
    std::printf("ready\n");
    std::fflush(stdout);
    loop.run([&](std::int64_t t_ns) { node.step(t_ns, loop.stats()); },
             [&] {
               if (rt::shutdown_requested()) return false;
               return max_duration_s <= 0.0 || static_cast<double>(clock.now_ns() - t_start) * 1e-9 < max_duration_s;
             });
    node.stop(clock.now_ns(), loop.stats());
    const auto& c = node.counters();
    spdlog::info(
        "stopped at t = {:.3f} s: {} ticks, {} overruns, {} motor commands ({} rejected), {} sim commands, "
        "{} NatNet frames, {} lag steps",
        node.simulation().time(), loop.stats().iterations, loop.stats().overruns, c.motor_commands, c.motor_rejected,
        c.sim_commands, c.natnet_frames, c.lag_steps);
    return rt::kExitOk;
  });
}
