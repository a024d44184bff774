// antiswing-mocap-bridge: NatNet client (OptiTrack Motive or antiswing-simulator) ->
// mocap/pose and mocap/status. Loads config/mocap_bridge.yaml (--config), opens the command
// and data sockets, runs MocapBridgeNode at rate_hz on Fast DDS until SIGINT/SIGTERM.
// See docs/mocap_bridge.md.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/mocap_bridge_node/mocap_bridge_node.hpp"
#include "antiswing/mocap_bridge_node/udp_ports.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"

int main(int argc, char** argv) {
  namespace rt = antiswing::runtime;
  namespace mb = antiswing::mocap_bridge_node;
  rt::CommonArgs args;
  double max_duration_s = 0.0;
  CLI::App app{"antiswing-mocap-bridge: NatNet (OptiTrack Motive) -> mocap/pose, mocap/status"};
  rt::add_common_options(app, args);
  rt::add_config_docs_flag<mb::MocapBridgeConfig>(app);
  app.add_option("--max-duration", max_duration_s, "stop after this many seconds of wall time (0: until SIGTERM)")
      ->check(CLI::Range(0.0, 1e6));
  return rt::run_main("mocap_bridge", app, argc, argv, [&] {
    const auto cfg = mb::load_mocap_bridge_config(args.config);
    auto ports = mb::open_udp_ports(cfg);
    antiswing::bus::FastDdsBus bus(args.domain, "mocap_bridge");
    mb::MocapBridgeNode node(bus, cfg, *ports.command, *ports.data);
    rt::WallClock clock;
    rt::FixedRateLoop loop(clock, cfg.rate_hz);
    const std::int64_t t_start = clock.now_ns();
    spdlog::info(
        "NatNet server {}:{} ({}), data {} port {}, NatNet {}, body {}, {}-up, domain {}", cfg.server_address,
        cfg.command_port, cfg.local_address,
        cfg.transport == "multicast" ? "multicast " + cfg.multicast_group : std::string("unicast"), cfg.data_port,
        cfg.natnet_version,
        cfg.rigid_body_name.empty() ? "id " + std::to_string(cfg.rigid_body_id) : "'" + cfg.rigid_body_name + "'",
        cfg.up_axis, args.domain);
    std::printf("ready\n");
    std::fflush(stdout);
    loop.run([&](std::int64_t t_ns) { node.step(t_ns, loop.stats()); },
             [&] {
               if (rt::shutdown_requested()) return false;
               return max_duration_s <= 0.0 || static_cast<double>(clock.now_ns() - t_start) * 1e-9 < max_duration_s;
             });
    node.stop(clock.now_ns(), loop.stats());
    const auto& c = node.core().counters();
    spdlog::info(
        "stopped in state {}: {} datagrams, {} frames, {} poses, {} decode errors, {} out of order, {} missed, "
        "{} without the body, {} untracked, {} rejected, last latency {:.4f} s",
        antiswing::mocap::state_name(node.core().state()), c.datagrams, c.frames, c.poses, c.decode_errors,
        c.out_of_order, c.frames_missed, c.body_missing, c.untracked, c.rejected, node.core().last_latency_s());
    return rt::kExitOk;
  });
}
