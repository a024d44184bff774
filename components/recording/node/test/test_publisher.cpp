// Test publisher for the recording tests (C++ and the npm-based JS tests): publishes, on
// Cyclone DDS, values the tests can predict, and optionally prints every sim/command it gets.
//   publish: vehicle/state k = 0..count-1: timestamp_sample = 1e9 + 4e6 k ns, timestamp = +1000,
//            q[i] = 0.1 i + 0.001 k, qd[i] = -q[i], pose_valid = swing_valid = valid = (k even);
//            setpoint once: p_WB = (0.5, -0.25, 1.0), psi = 0.125, timestamp_sample = 1e9;
//            safety/status for every 10th k: state = (k / 10) % 4, violated_rules = k,
//            reason = "rule <k>", timestamp_sample = 1e9 + 4e6 k.
//   --listen-sim-command S: print "sim_command <id> <kind> <fx> <fy> <fz> <duration>" per
//            sample for S seconds (or until SIGTERM).
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"

namespace bus = antiswing::bus;
namespace rt = antiswing::runtime;
using namespace std::chrono_literals;

namespace {
/// A writer of `topic` that keeps its last `depth` samples. The product's status and command
/// writers keep one (the latest value wins), so a reliable sample lost on a loaded loopback and
/// replaced by the next before the writer's heartbeat asks for it cannot be resent. The tests
/// count every sample, so this publisher keeps all it writes until they are acknowledged.
template <class T>
bus::Publisher<T> writer_keeping(bus::CycloneParticipant& dp, bus::CycloneTopic<T> topic, int depth) {
  topic.info.qos.depth = depth;
  return dp.publisher(topic);
}
}  // namespace

int main(int argc, char** argv) {
  rt::CommonArgs args;
  CLI::App app{"antiswing recording test publisher"};
  rt::add_common_options(app, args);
  int count = 100, readers = 1;
  double rate = 250.0, listen_s = 0.0;
  app.add_option("--count", count, "vehicle/state samples");
  app.add_option("--rate", rate, "Hz");
  app.add_option("--wait-readers", readers, "readers to wait for on each topic before publishing");
  app.add_option("--listen-sim-command", listen_s, "print sim/command samples for this many seconds");
  return rt::run_main("recording-test-publisher", app, argc, argv, [&] {
    bus::CycloneParticipant dp(args.domain);
    if (listen_s > 0) {
      auto sub = dp.subscriber(bus::cyclone_topics::kSimCommand);
      sub.on_sample([](const antiswing_msg_SimCommand& m) {
        std::printf("sim_command %u %u %.6g %.6g %.6g %.6g\n", m.command_id, m.kind, m.force_W[0], m.force_W[1],
                    m.force_W[2], m.duration_s);
        std::fflush(stdout);
      });
      std::printf("ready\n");
      std::fflush(stdout);
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(listen_s);
      while (!rt::shutdown_requested() && std::chrono::steady_clock::now() < end) {
        sub.poll();
        std::this_thread::sleep_for(2ms);
      }
      return 0;
    }
    const int depth = count + 1;
    auto state = writer_keeping(dp, bus::cyclone_topics::kVehicleState, depth);
    auto setpoint = writer_keeping(dp, bus::cyclone_topics::kSetpoint, depth);
    auto safety = writer_keeping(dp, bus::cyclone_topics::kSafetyStatus, depth);
    if (readers > 0 && !(state.wait_for_readers(readers, 20s) && setpoint.wait_for_readers(readers, 20s) &&
                         safety.wait_for_readers(readers, 20s))) {
      std::fprintf(stderr, "recording-test-publisher: no reader matched\n");
      return 1;
    }
    antiswing_msg_Setpoint sp{};
    sp.timestamp_sample = 1'000'000'000;
    sp.timestamp = sp.timestamp_sample + 1000;
    sp.p_WB[0] = 0.5;
    sp.p_WB[1] = -0.25;
    sp.p_WB[2] = 1.0;
    sp.psi = 0.125;
    setpoint.publish(sp);
    // The reliable set-point acknowledged: the recorder's side of discovery has seen this
    // participant's writers too, so the best-effort states that follow are not dropped.
    if (readers > 0 && !setpoint.flush(10s)) {
      std::fprintf(stderr, "recording-test-publisher: setpoint not acknowledged\n");
      return 1;
    }
    const auto period = std::chrono::duration<double>(1.0 / rate);
    auto next = std::chrono::steady_clock::now();
    for (int k = 0; k < count && !rt::shutdown_requested(); ++k) {
      antiswing_msg_VehicleState s{};
      s.timestamp_sample = 1'000'000'000ull + 4'000'000ull * static_cast<unsigned long long>(k);
      s.timestamp = s.timestamp_sample + 1000;
      for (int i = 0; i < 8; ++i) {
        s.q[i] = 0.1 * i + 0.001 * k;
        s.qd[i] = -s.q[i];
      }
      s.pose_valid = s.swing_valid = s.valid = (k % 2 == 0);
      state.publish(s);
      if (k % 10 == 0) {
        antiswing_msg_SafetyStatus st{};
        st.timestamp_sample = s.timestamp_sample;
        st.timestamp = s.timestamp;
        st.state = static_cast<std::uint8_t>((k / 10) % 4);
        st.violated_rules = static_cast<std::uint32_t>(k);
        std::snprintf(st.reason, sizeof st.reason, "rule %d", k);
        safety.publish(st);
      }
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
    state.flush(2s);
    setpoint.flush(2s);
    safety.flush(2s);
    std::printf("published %d\n", count);
    std::fflush(stdout);
    return 0;
  });
}
