// antiswing-bench: the measuring pieces of deploy/bench.sh (docs/performance.md).
//   antiswing-bench pong --domain N                       answer pings until told to stop
//   antiswing-bench ping --domain N [--rate HZ] [--count N] [--reliable]   JSON on stdout
//   antiswing-bench latency RUN.mcap --rate HZ            the graph's chain and loop steadiness, JSON
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "antiswing/bench/latency.hpp"
#include "antiswing/bench/pingpong.hpp"
#include "antiswing/recording/idl.hpp"
#include "antiswing/recording/mcap.hpp"

namespace {

namespace bench = antiswing::bench;
namespace rec = antiswing::recording;
using nlohmann::json;

json to_json(const bench::LatencyStats& s) {
  return {{"count", s.count},   {"mean_us", s.mean_us}, {"min_us", s.min_us}, {"median_us", s.median_us},
          {"p99_us", s.p99_us}, {"p999_us", s.p999_us}, {"max_us", s.max_us}};
}

json to_json(const bench::PeriodStats& p) {
  return {{"intervals", p.intervals}, {"nominal_s", p.nominal_s}, {"mean_s", p.mean_s}, {"jitter_s", p.jitter_s},
          {"max_s", p.max_s},         {"p999_s", p.p999_s},       {"late", p.late}};
}

struct Status {
  double t_ns = 0, rate_hz = 0, period_mean_s = 0, period_max_s = 0, period_jitter_s = 0;
  double iterations = 0, overruns = 0;
};

json status_json(const Status& s) {
  return {{"rate_hz", s.rate_hz},           {"period_mean_s", s.period_mean_s},
          {"period_max_s", s.period_max_s}, {"period_jitter_s", s.period_jitter_s},
          {"iterations", s.iterations},     {"overruns", s.overruns}};
}

/// The chain's stamps, the publish stamps of the loops and the heartbeats of a recording;
/// only what was published from the first armed motor command to the last motor command.
json analyse(const std::string& path, double rate_hz) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const rec::McapContents file = rec::read_mcap(bytes);
  struct Decoder {
    rec::IdlSchema schema;
    std::string type, topic;
  };
  std::map<std::uint16_t, Decoder> dec;
  for (const auto& [id, ch] : file.channels) {
    const auto s = file.schemas.find(ch.schema_id);
    if (s == file.schemas.end() || s->second.encoding != "omgidl") continue;
    dec.emplace(id, Decoder{rec::IdlSchema::parse(s->second.data), s->second.name, ch.topic});
  }
  std::map<std::string, std::vector<bench::Stamp>> stamps;
  std::vector<bench::Stamp> armed_motors;
  std::map<std::string, std::vector<Status>> beats;
  for (const auto& m : file.messages) {
    const auto d = dec.find(m.channel_id);
    if (d == dec.end()) continue;
    const std::string& topic = d->second.topic;
    if (topic != "sensors/imu" && topic != "mocap/pose" && topic != "vehicle/state" && topic != "control/wrench" &&
        topic != "actuators/motors" && topic != "component/status")
      continue;
    try {
      const rec::CdrSample s = rec::decode_cdr(d->second.schema, d->second.type, m.data);
      const bench::Stamp st{static_cast<std::uint64_t>(s.number("timestamp_sample")),
                            static_cast<std::uint64_t>(s.number("timestamp"))};
      if (topic == "component/status") {
        const rec::CdrValue* name = s.get("name");
        beats[name ? name->text : "?"].push_back(Status{
            static_cast<double>(st.publish_ns), s.number("rate_hz"), s.number("period_mean_s"),
            s.number("period_max_s"), s.number("period_jitter_s"), s.number("iterations"), s.number("overruns")});
        continue;
      }
      stamps[topic].push_back(st);
      if (topic == "actuators/motors" && s.number("armed") != 0.0) armed_motors.push_back(st);
    } catch (const rec::CdrError&) {
      continue;
    }
  }
  if (armed_motors.empty()) throw std::runtime_error(path + ": no armed actuators/motors sample (was --arm given?)");
  // The window: from the first armed motor command to the last motor command (armed or not:
  // a flight that fell into FAILSAFE and was disarmed still ran its loops to the end).
  std::uint64_t t0 = armed_motors.front().publish_ns, t1 = t0;
  for (const auto& m : armed_motors) t0 = std::min(t0, m.publish_ns);
  for (const auto& m : stamps["actuators/motors"]) t1 = std::max(t1, m.publish_ns);
  const auto window = [&](const std::vector<bench::Stamp>& v) {
    std::vector<bench::Stamp> out;
    for (const auto& s : v) {
      if (s.publish_ns >= t0 && s.publish_ns <= t1) out.push_back(s);
    }
    return out;
  };
  bench::ChainStamps c;
  c.imu = window(stamps["sensors/imu"]);
  c.pose = window(stamps["mocap/pose"]);
  c.state = window(stamps["vehicle/state"]);
  c.wrench = window(stamps["control/wrench"]);
  c.motors = window(stamps["actuators/motors"]);
  const bench::ChainLatency l = bench::chain_latency(c);

  json out;
  out["file"] = path;
  out["window_s"] = static_cast<double>(t1 - t0) * 1e-9;
  std::uint64_t last_armed = t0;
  for (const auto& m : armed_motors) last_armed = std::max(last_armed, m.publish_ns);
  out["armed_s"] = static_cast<double>(last_armed - t0) * 1e-9;
  out["samples"] = {{"sensors/imu", c.imu.size()},
                    {"mocap/pose", c.pose.size()},
                    {"vehicle/state", c.state.size()},
                    {"control/wrench", c.wrench.size()},
                    {"actuators/motors", c.motors.size()}};
  out["chain"] = {{"imu_chains", l.imu_chains},
                  {"imu_publish", to_json(l.imu_publish)},
                  {"imu_to_state", to_json(l.imu_to_state)},
                  {"state_to_wrench", to_json(l.state_to_wrench)},
                  {"wrench_to_motors", to_json(l.wrench_to_motors)},
                  {"imu_pub_to_motors", to_json(l.imu_pub_to_motors)},
                  {"imu_to_motors", to_json(l.imu_to_motors)},
                  {"pose_chains", l.pose_chains},
                  {"pose_publish", to_json(l.pose_publish)},
                  {"pose_to_state", to_json(l.pose_to_state)},
                  {"pose_to_motors", to_json(l.pose_to_motors)}};
  const auto pubs = [](const std::vector<bench::Stamp>& v) {
    std::vector<std::uint64_t> t;
    t.reserve(v.size());
    for (const auto& s : v) t.push_back(s.publish_ns);
    return t;
  };
  out["periods"] = {{"control/wrench", to_json(bench::period_stats(pubs(c.wrench), rate_hz))},
                    {"actuators/motors", to_json(bench::period_stats(pubs(c.motors), rate_hz))},
                    {"vehicle/state", to_json(bench::period_stats(pubs(c.state), rate_hz))}};
  // Heartbeats: counters over the armed window (last beat before arming to the last beat
  // inside it) and the whole-run figures of the last beat.
  json hb = json::object();
  for (const auto& [name, v] : beats) {
    const Status* before = nullptr;
    const Status* last_in = nullptr;
    for (const auto& s : v) {
      if (s.t_ns <= static_cast<double>(t0)) before = &s;
      if (s.t_ns <= static_cast<double>(t1)) last_in = &s;
    }
    json e;
    e["last"] = status_json(v.back());
    if (before != nullptr && last_in != nullptr && last_in != before) {
      e["window_iterations"] = last_in->iterations - before->iterations;
      e["window_overruns"] = last_in->overruns - before->overruns;
      e["window_s"] = (last_in->t_ns - before->t_ns) * 1e-9;
    }
    hb[name] = e;
  }
  out["heartbeats"] = hb;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"antiswing-bench: the measuring pieces of deploy/bench.sh (docs/performance.md)"};
  app.require_subcommand(1);
  bench::PingPongOptions opt;
  double idle_s = 30.0;
  auto* pong = app.add_subcommand("pong", "answer pings (Fast DDS) until the ping says stop or nothing comes");
  pong->add_option("--domain", opt.domain, "DDS domain")->check(CLI::Range(0, 232));
  pong->add_flag("--reliable", opt.reliable, "RELIABLE (command QoS) instead of BEST_EFFORT (vehicle/state's QoS)");
  pong->add_option("--idle-timeout", idle_s, "s without a ping after which the pong exits")->check(CLI::PositiveNumber);
  auto* ping = app.add_subcommand("ping", "send pings (Fast DDS), print the latency statistics as JSON");
  ping->add_option("--domain", opt.domain, "DDS domain")->check(CLI::Range(0, 232));
  ping->add_option("--rate", opt.rate_hz, "pings per second; 0: back-to-back")->check(CLI::NonNegativeNumber);
  ping->add_option("--count", opt.count, "measured pings")->check(CLI::Range(1, 10'000'000));
  ping->add_option("--warmup", opt.warmup, "pings sent before measuring")->check(CLI::Range(0, 1'000'000));
  ping->add_flag("--reliable", opt.reliable, "RELIABLE (command QoS) instead of BEST_EFFORT (vehicle/state's QoS)");
  std::string mcap;
  double rate_hz = 250.0;
  auto* lat = app.add_subcommand("latency", "the graph's chain latency and loop steadiness from a recording, JSON");
  lat->add_option("recording", mcap, "MCAP file of an armed flight (antiswing-launch --arm --record)")->required();
  lat->add_option("--rate", rate_hz, "control rate of the flight, Hz")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    if (*pong) {
      bench::run_pong(opt, idle_s);
    } else if (*ping) {
      const auto r = bench::run_ping(opt);
      json out = {{"vendor", "fastdds"},
                  {"mode", opt.rate_hz > 0 ? "periodic" : "back-to-back"},
                  {"rate_hz", opt.rate_hz},
                  {"qos", opt.reliable ? "reliable" : "best_effort"},
                  {"payload_bytes", r.payload_bytes},
                  {"sent", r.sent},
                  {"lost", r.lost},
                  {"rtt", to_json(bench::latency_stats(r.rtt_ns))},
                  {"one_way", to_json(bench::latency_stats(r.one_way_ns))}};
      std::cout << out.dump() << "\n";
    } else {
      std::cout << analyse(mcap, rate_hz).dump() << "\n";
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "antiswing-bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
