// antiswing-estimator: the state-estimator process (docs/estimator.md). Loads
// config/estimator.yaml (--config), then runs EstimatorNode at rate_hz on Fast DDS until
// SIGINT/SIGTERM.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/estimator_node/estimator_node.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"

int main(int argc, char** argv) {
  namespace rt = antiswing::runtime;
  namespace en = antiswing::estimator_node;
  rt::CommonArgs args;
  CLI::App app{"antiswing-estimator: mocap/pose, sensors/imu, payload/swing -> vehicle/state"};
  rt::add_common_options(app, args);
  rt::add_config_docs_flag<en::EstimatorNodeConfig>(app);
  return rt::run_main("estimator", app, argc, argv, [&] {
    const auto cfg = en::load_estimator_config(args.config);
    antiswing::bus::FastDdsBus bus(args.domain, "estimator");
    rt::WallClock clock;
    rt::FixedRateLoop loop(clock, cfg.rate_hz);
    en::EstimatorNode node(bus, cfg);
    spdlog::info("estimator at {} Hz on domain {}", cfg.rate_hz, args.domain);
    std::printf("ready\n");
    std::fflush(stdout);
    loop.run([&](std::int64_t t_ns) { node.step(t_ns, loop.stats()); }, [] { return !rt::shutdown_requested(); });
    node.stop(clock.now_ns(), loop.stats());
    const auto& s = node.stats();
    const auto& c = node.core().stats();
    spdlog::info(
        "stopped after {} ticks ({} overruns): {} states published; fused {} IMU, {} poses, {} swings; {} "
        "rejected inputs, {} gated poses, {} gated swings, {} mocap dropouts",
        loop.stats().iterations, loop.stats().overruns, s.published, c.imu_accepted, c.pose_accepted, c.swing_accepted,
        node.rejected_inputs(), c.pose_gated, c.swing_gated, c.pose_dropouts);
    return rt::kExitOk;
  });
}
