// antiswing-controller: the controller process (docs/controller_node.md). Loads
// config/controller_node.yaml (--config) and the gains file it names, then runs ControllerNode
// at rate_hz on Fast DDS until SIGINT/SIGTERM.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "antiswing/bus/dds_profiles.hpp"
#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/controller_node/controller_node.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"

int main(int argc, char** argv) {
  namespace rt = antiswing::runtime;
  namespace cn = antiswing::controller_node;
  rt::CommonArgs args;
  CLI::App app{"antiswing-controller: vehicle/state, setpoint, safety/status -> control/wrench, control/status"};
  rt::add_common_options(app, args);
  rt::add_config_docs_flag<cn::ControllerNodeConfig>(app);
  return rt::run_main("controller", app, argc, argv, [&] {
    const cn::ControllerSetup setup = cn::load_controller_setup(args.config, antiswing::bus::config_root().string());
    const auto& cfg = setup.cfg;
    const auto& gains = setup.gains;
    const std::string& gains_file = setup.gains_file;
    // The gains were chosen for the file's rate; a slower loop (or slower states) may not be stable with
    // them (docs/controller_node.md, "Loop rate").
    if (cfg.rate_hz < gains.rate_hz) {
      spdlog::warn("loop at {} Hz but the gains in {} are for {} Hz: check stability at this rate", cfg.rate_hz,
                   gains_file, gains.rate_hz);
    } else if (cfg.rate_hz != gains.rate_hz) {
      spdlog::info("loop at {} Hz; the gains file says {} Hz", cfg.rate_hz, gains.rate_hz);
    }
    antiswing::bus::FastDdsBus bus(args.domain, "controller");
    rt::WallClock clock;
    rt::FixedRateLoop loop(clock, cfg.rate_hz);
    cn::ControllerNode node(bus, cfg, gains);
    spdlog::info("controller '{}' from {} at {} Hz on domain {}", cfg.controller, gains_file, cfg.rate_hz, args.domain);
    std::printf("ready\n");
    std::fflush(stdout);
    loop.run([&](std::int64_t t_ns) { node.step(t_ns, loop.stats()); }, [] { return !rt::shutdown_requested(); });
    node.stop(clock.now_ns(), loop.stats());
    const auto& s = node.stats();
    spdlog::info(
        "stopped after {} ticks ({} overruns): {} states accepted, {} wrenches, {} rejected inputs, {} stale "
        "episodes",
        loop.stats().iterations, loop.stats().overruns, s.states_accepted, s.wrenches, s.rejected_inputs(),
        s.stale_episodes);
    return rt::kExitOk;
  });
}
