// antiswing-mixer: the mixer process (docs/mixer.md). Loads config/mixer.yaml (--config) and
// the vehicle file it names, then runs MixerNode at rate_hz on Fast DDS until SIGINT/SIGTERM,
// writing the ESC pulses through sysfs PWM when `output` says so.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <string>

#include "antiswing/bus/dds_profiles.hpp"
#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/mixer_node/mixer_node.hpp"
#include "antiswing/pwm/sysfs_pwm.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/filesystem.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"

int main(int argc, char** argv) {
  namespace rt = antiswing::runtime;
  namespace mn = antiswing::mixer_node;
  rt::CommonArgs args;
  CLI::App app{"antiswing-mixer: control/wrench, safety/status, command/arming -> actuators/motors (and ESC PWM)"};
  rt::add_common_options(app, args);
  rt::add_config_docs_flag<mn::MixerNodeConfig>(app);
  return rt::run_main("mixer", app, argc, argv, [&] {
    const mn::MixerSetup setup = mn::load_mixer_setup(args.config, antiswing::bus::config_root().string());
    const auto& cfg = setup.cfg;
    const auto& vehicle = setup.vehicle;
    const std::string& vehicle_file = setup.vehicle_file;
    std::unique_ptr<antiswing::pwm::SysfsPwmOutput> pwm;
    if (cfg.output != "dds") pwm = std::make_unique<antiswing::pwm::SysfsPwmOutput>(cfg.pwm);
    if (cfg.output != "dds" && cfg.pwm.create_dirs) {  // a plain directory stands in for sysfs
      if (const auto w = rt::emulation_path_warning("pwm.root", cfg.pwm.root)) spdlog::warn("{}", *w);
    }
    antiswing::bus::FastDdsBus bus(args.domain, "mixer");
    rt::WallClock clock;
    rt::FixedRateLoop loop(clock, cfg.rate_hz);
    mn::MixerNode node(bus, cfg, vehicle, pwm.get());
    spdlog::info("mixer: vehicle {}, output {}, {} Hz, command timeout {} s, monitor timeout {} s ({}), domain {}",
                 vehicle_file, cfg.output, cfg.rate_hz, cfg.command_timeout_s, cfg.monitor_timeout_s,
                 cfg.require_safety_monitor ? "required" : "not required", args.domain);
    std::printf("ready\n");
    std::fflush(stdout);
    loop.run([&](std::int64_t t_ns) { node.step(t_ns, loop.stats()); }, [] { return !rt::shutdown_requested(); });
    node.stop(clock.now_ns(), loop.stats());
    const auto& s = node.stats();
    spdlog::info(
        "stopped after {} ticks ({} overruns) in {}: {} wrenches ({} rejected), {} arming commands, {} "
        "transitions, {} refusals",
        loop.stats().iterations, loop.stats().overruns, antiswing::mixer::to_string(node.state()), s.wrenches,
        s.rejected_wrenches, s.commands, node.arming().transitions(), node.arming().refusals());
    return rt::kExitOk;
  });
}
