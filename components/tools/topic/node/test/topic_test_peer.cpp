// A Fast DDS peer for the topic tools' integration test (docs/tools.md, Tests): publishes
// vehicle/state at --rate Hz with values the test predicts (q[i] = i + 0.5, timestamp_sample
// --age-ms behind the publish time) and safety/status (WARNING, SWING_ANGLE), emulates the
// mixer's arming answer on actuators/status (--refuse-arm: every ARM refused), and prints
// every command/arming and sim/command it receives on stdout. Prints "ready" once its
// endpoints exist; runs until SIGTERM.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/bus/text.hpp"
#include "antiswing/bus/topics.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"

namespace msg = antiswing::msg;
namespace topics = antiswing::bus::topics;

int main(int argc, char** argv) {
  namespace rt = antiswing::runtime;
  rt::CommonArgs args;
  double rate_hz = 50.0, age_ms = 20.0;
  bool refuse_arm = false;
  CLI::App app{"topic tools test peer (Fast DDS)"};
  rt::add_common_options(app, args);
  app.add_option("--rate", rate_hz, "vehicle/state rate, Hz")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--age-ms", age_ms, "timestamp_sample this far behind the publish time, ms")
      ->check(CLI::Range(0.0, 1e4));
  app.add_flag("--refuse-arm", refuse_arm, "refuse every ARM");
  return rt::run_main("topic_test_peer", app, argc, argv, [&] {
    antiswing::bus::FastDdsBus bus(args.domain, "topic_test_peer");
    auto state_pub = bus.publisher(topics::kVehicleState);
    auto safety_pub = bus.publisher(topics::kSafetyStatus);
    auto mixer_pub = bus.publisher(topics::kMixerStatus);
    auto arming_sub = bus.subscriber(topics::kArming);
    auto sim_sub = bus.subscriber(topics::kSimCommand);
    msg::MixerStatus mixer;
    mixer.state(0);
    const auto now_ns = [] {
      return static_cast<std::uint64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
              .count());
    };
    const auto publish_mixer = [&] {
      mixer.timestamp(now_ns());
      mixer.timestamp_sample(mixer.timestamp());
      mixer_pub.publish(mixer);
    };
    publish_mixer();
    msg::SafetyStatus safety;
    safety.state(1);
    safety.previous_state(0);
    safety.violated_rules(1U << 3);
    safety.cause_rules(1U << 3);
    safety.worst_rule(3);
    safety.worst_value(0.2);
    safety.worst_limit(0.17);
    safety.transitions(1);
    antiswing::bus::set_text(safety.reason(), "test peer: swing angle");
    safety.timestamp(now_ns());
    safety_pub.publish(safety);
    arming_sub.on_sample([&](const msg::ArmingCommand& c) {
      std::printf("arming kind %d id %u source '%s'\n", static_cast<int>(c.kind()), c.command_id(),
                  std::string(antiswing::bus::get_text(c.source())).c_str());
      std::fflush(stdout);
      const int target = c.kind() == 0 ? 1 : c.kind() == 2 ? 3 : 0;
      if ((c.kind() == 0 && refuse_arm) || target == mixer.state()) {
        mixer.refusals(mixer.refusals() + 1);
        antiswing::bus::set_text(mixer.reason(), refuse_arm ? "ARM refused: safety state WARNING" : "already there");
      } else {
        mixer.previous_state(mixer.state());
        mixer.state(static_cast<std::uint8_t>(target));
        mixer.transitions(mixer.transitions() + 1);
        antiswing::bus::set_text(mixer.reason(), "operator command");
      }
      publish_mixer();
    });
    sim_sub.on_sample([](const msg::SimCommand& c) {
      std::printf("sim kind %d force %g %g %g wind %g %g %g duration %g\n", static_cast<int>(c.kind()), c.force_W()[0],
                  c.force_W()[1], c.force_W()[2], c.wind_W()[0], c.wind_W()[1], c.wind_W()[2], c.duration_s());
      std::fflush(stdout);
    });
    std::printf("ready\n");
    std::fflush(stdout);
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
    auto next = std::chrono::steady_clock::now();
    while (!rt::shutdown_requested()) {
      msg::VehicleState s;
      for (int i = 0; i < 8; ++i) s.q()[static_cast<std::size_t>(i)] = i + 0.5;
      s.valid(true);
      s.timestamp(now_ns());
      s.timestamp_sample(s.timestamp() - static_cast<std::uint64_t>(age_ms * 1e6));
      state_pub.publish(s);
      arming_sub.poll();
      sim_sub.poll();
      next += period;
      std::this_thread::sleep_until(next);
    }
    return rt::kExitOk;
  });
}
