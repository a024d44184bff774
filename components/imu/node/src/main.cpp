// antiswing-imu: the IMU reader process (docs/imu.md). Loads config/imu.yaml (--config), opens
// the Linux IIO device (buffered character device or sysfs polling) and runs ImuNode at
// rate_hz on Fast DDS until SIGINT/SIGTERM. A missing device is retried with backoff.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/imu_node/imu_node.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"

int main(int argc, char** argv) {
  namespace rt = antiswing::runtime;
  namespace in = antiswing::imu_node;
  rt::CommonArgs args;
  CLI::App app{"antiswing-imu: Linux IIO IMU -> sensors/imu (body frame)"};
  rt::add_common_options(app, args);
  rt::add_config_docs_flag<in::ImuNodeConfig>(app);
  return rt::run_main("imu", app, argc, argv, [&] {
    const auto cfg = rt::load_config<in::ImuNodeConfig>(args);
    in::check_config(cfg, args.config.empty() ? "<defaults>" : args.config);
    antiswing::bus::FastDdsBus bus(args.domain, "imu");
    in::SysfsIioSource source(in::sysfs_config(cfg));
    rt::WallClock clock;
    rt::FixedRateLoop loop(clock, cfg.rate_hz);
    in::ImuNode node(bus, cfg, &source);
    spdlog::info("imu: {} mode, {}/{}, body axes ({}, {}, {}), {} Hz on domain {}", cfg.mode, cfg.sysfs_root,
                 cfg.device.empty() ? "<name " + cfg.device_name + ">" : cfg.device, cfg.body_x, cfg.body_y, cfg.body_z,
                 cfg.rate_hz, args.domain);
    std::printf("ready\n");
    std::fflush(stdout);
    loop.run([&](std::int64_t t_ns) { node.step(t_ns, loop.stats()); }, [] { return !rt::shutdown_requested(); });
    node.stop(clock.now_ns(), loop.stats());
    const auto& s = node.stats();
    spdlog::info(
        "stopped after {} ticks: {} samples, {} published, {} rejected inputs, {} open failures, {} "
        "disconnects, {} truncated records",
        loop.stats().iterations, s.samples, s.published, s.rejected_inputs(), s.open_failures, s.disconnects,
        source.truncated_records());
    return rt::kExitOk;
  });
}
