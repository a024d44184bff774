// antiswing-safety-monitor: the safety monitor process (docs/safety.md), on Cyclone DDS (C
// API) while the control path runs on Fast DDS. Loads config/safety_monitor.yaml (--config),
// then runs SafetyMonitorNode at rate_hz until SIGINT/SIGTERM.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <string>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"
#include "antiswing/safety_monitor/cyclone_ports.hpp"
#include "antiswing/safety_monitor/safety_monitor_node.hpp"

int main(int argc, char** argv) {
  namespace rt = antiswing::runtime;
  namespace sm = antiswing::safety_monitor;
  rt::CommonArgs args;
  CLI::App app{"antiswing-safety-monitor (Cyclone DDS): every topic of the graph -> safety/status"};
  rt::add_common_options(app, args);
  rt::add_config_docs_flag<sm::SafetyMonitorConfig>(app);
  return rt::run_main("safety_monitor", app, argc, argv, [&] {
    const auto cfg = sm::load_safety_monitor_config(args.config);
    antiswing::bus::CycloneParticipant dp(args.domain);
    sm::CycloneMonitorPorts ports(dp);
    rt::WallClock clock;
    rt::FixedRateLoop loop(clock, cfg.rate_hz);
    sm::SafetyMonitorNode node(ports, cfg, &clock);
    spdlog::info("safety monitor at {} Hz on domain {} (Cyclone DDS); safety/status every {} s", cfg.rate_hz,
                 args.domain, cfg.publish_period_s);
    std::printf("ready\n");
    std::fflush(stdout);
    loop.run([&](std::int64_t t_ns) { node.step(t_ns, loop.stats()); }, [] { return !rt::shutdown_requested(); });
    node.stop(clock.now_ns(), loop.stats());
    const auto& d = node.decision();
    spdlog::info(
        "stopped after {} ticks ({} overruns): state {}, {} transitions, {} non-finite samples, {} "
        "safety/status published",
        loop.stats().iterations, loop.stats().overruns, antiswing::safety::state_name(d.state), d.transitions,
        d.non_finite_samples, node.published());
    return rt::kExitOk;
  });
}
