// antiswing-swing-sensor: the payload-swing sensor process (docs/swing_sensor.md). Loads
// config/swing_sensor.yaml (--config), opens the pot's evdev device or FIFO (source evdev) or
// subscribes payload/swing_raw (source swing_raw), and runs SwingSensorNode at rate_hz on
// Fast DDS until SIGINT/SIGTERM. A missing device is not fatal: it is retried with backoff.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/evdev/event_stream.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"
#include "antiswing/swing_node/swing_sensor_node.hpp"

int main(int argc, char** argv) {
  namespace rt = antiswing::runtime;
  namespace sn = antiswing::swing_node;
  rt::CommonArgs args;
  CLI::App app{"antiswing-swing-sensor: joystick pot (evdev) or payload/swing_raw -> payload/swing"};
  rt::add_common_options(app, args);
  rt::add_config_docs_flag<sn::SwingSensorNodeConfig>(app);
  return rt::run_main("swing_sensor", app, argc, argv, [&] {
    const auto cfg = sn::load_swing_sensor_config(args.config);
    antiswing::bus::FastDdsBus bus(args.domain, "swing_sensor");
    std::unique_ptr<antiswing::evdev::DeviceEventStream> device;
    if (cfg.source == "evdev") device = std::make_unique<antiswing::evdev::DeviceEventStream>(cfg.device_path);
    rt::WallClock clock;
    rt::FixedRateLoop loop(clock, cfg.rate_hz);
    sn::SwingSensorNode node(bus, cfg, device.get());
    spdlog::info("swing sensor: source {}{}, attitude from {}, {} Hz on domain {}", cfg.source,
                 cfg.source == "evdev" ? " " + cfg.device_path : std::string(), cfg.attitude_source, cfg.rate_hz,
                 args.domain);
    std::printf("ready\n");
    std::fflush(stdout);
    loop.run([&](std::int64_t t_ns) { node.step(t_ns, loop.stats()); }, [] { return !rt::shutdown_requested(); });
    node.stop(clock.now_ns(), loop.stats());
    const auto& s = node.stats();
    spdlog::info(
        "stopped after {} ticks: {} readings, {} accepted, {} published ({} invalid), {} rejected inputs, {} "
        "open failures, {} disconnects",
        loop.stats().iterations, s.readings, s.accepted, s.published, s.published_invalid, s.rejected_inputs(),
        s.open_failures, s.disconnects);
    return rt::kExitOk;
  });
}
