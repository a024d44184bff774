// antiswing-heartbeat: the smallest node of the graph. Publishes component/status at its
// configured rate through the common runtime (flags, config, loop, shutdown, heartbeat).
// Used by the runtime's process-level tests and as a liveness probe of a running graph.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/heartbeat.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"

namespace {

struct HeartbeatNodeConfig {
  std::string name = "heartbeat";
  double rate_hz = 50.0;         // Hz
  double status_period_s = 1.0;  // s
  std::int64_t max_iterations = 0;
};

void visit_config(antiswing::config::Visitor& v, HeartbeatNodeConfig& c) {
  using antiswing::config::field;
  field(v, "name", c.name, "component name reported on component/status");
  field(v, "rate_hz", c.rate_hz, {.unit = "Hz", .min = 0.1, .max = 1000.0, .description = "loop rate"});
  field(v, "status_period_s", c.status_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "heartbeat period"});
  field(v, "max_iterations", c.max_iterations,
        {.unit = "", .min = 0, .max = 1e12, .description = "stop after this many ticks (0: run until SIGTERM)"});
}

}  // namespace

int main(int argc, char** argv) {
  namespace rt = antiswing::runtime;
  rt::CommonArgs args;
  CLI::App app{"antiswing-heartbeat: publishes component/status at a fixed rate"};
  rt::add_common_options(app, args);
  rt::add_config_docs_flag<HeartbeatNodeConfig>(app);
  return rt::run_main("heartbeat", app, argc, argv, [&] {
    const auto cfg = rt::load_config<HeartbeatNodeConfig>(args);
    antiswing::bus::FastDdsBus bus(args.domain, cfg.name);
    rt::WallClock clock;
    rt::FixedRateLoop loop(clock, cfg.rate_hz);
    rt::Heartbeat heartbeat(bus, cfg.name, cfg.rate_hz, cfg.status_period_s);
    spdlog::info("running at {} Hz on domain {}", cfg.rate_hz, args.domain);
    std::printf("ready\n");
    std::fflush(stdout);
    loop.run([&](std::int64_t t_ns) { heartbeat.update(t_ns, loop.stats(), rt::Health::kOk, 0); },
             [] { return !rt::shutdown_requested(); }, static_cast<std::uint64_t>(cfg.max_iterations));
    heartbeat.publish_stopping(clock.now_ns(), loop.stats(), 0);
    spdlog::info("stopped after {} ticks, {} overruns", loop.stats().iterations, loop.stats().overruns);
    return rt::kExitOk;
  });
}
