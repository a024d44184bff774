// antiswing-topic: the topic tools on Cyclone DDS, an independent observer of the Fast DDS
// graph (docs/tools.md). `antiswing topic list|echo|hz|delay`, `antiswing safety`,
// `antiswing push|wind|clasp|unclasp` and `antiswing arm|disarm|kill|reset` run this program.
// Exit codes: 0 done; 1 nothing to observe or no answer in time (one line saying why, e.g. the
// QoS policy a reader could not match); 2 bad input (one line); 3 the mixer refused the command.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/bus/text.hpp"
#include "antiswing/recording/recording_node.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"
#include "antiswing/topic/observer.hpp"

namespace {

namespace rt = antiswing::runtime;
namespace bus = antiswing::bus;
namespace rec = antiswing::recording;
namespace tp = antiswing::topic;
using antiswing::config::ConfigError;
using Clock = std::chrono::steady_clock;

constexpr int kExitRefused = 3;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}
std::chrono::nanoseconds seconds(double s) { return std::chrono::nanoseconds(static_cast<std::int64_t>(s * 1e9)); }
void pause_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

/// Prints a line on stdout at once (the tools are watched live and by tests).
void out(const std::string& line) {
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}
/// A failure line on stderr, then exit code 1.
int fail(const std::string& line) {
  std::fprintf(stderr, "antiswing-topic: %s\n", line.c_str());
  return rt::kExitFailure;
}

/// Flags that replace one policy of the reader's QoS (to test a graph, or to show a mismatch).
struct QosOverride {
  std::string reliability;  // "", reliable, best_effort
  std::string durability;   // "", volatile, transient_local
  std::optional<double> deadline_s;
};

void add_qos_flags(CLI::App* sub, QosOverride& o) {
  sub->add_option("--reliability", o.reliability, "request this reliability instead of the publisher's")
      ->check(CLI::IsMember({"reliable", "best_effort"}));
  sub->add_option("--durability", o.durability, "request this durability instead of the publisher's")
      ->check(CLI::IsMember({"volatile", "transient_local"}));
  sub->add_option("--deadline", o.deadline_s, "request this deadline, s (0: infinite) instead of the publisher's")
      ->check(CLI::Range(0.0, 3600.0));
}

struct Resolved {
  std::string type;
  tp::EndpointQos qos;
  std::vector<tp::Endpoint> writers;
};

/// The type and the reader QoS for `topic`: the first discovered writer's (waiting up to
/// `wait_s` for one), else the topic table's. Unknown everywhere: ConfigError (exit 2).
Resolved resolve(tp::Discovery& disc, const std::string& topic, double wait_s, const QosOverride& o, int domain) {
  Resolved r;
  const auto end = Clock::now() + seconds(wait_s);
  for (;;) {
    disc.poll();
    r.writers = disc.writers(topic);
    if (!r.writers.empty() || Clock::now() >= end) break;
    pause_ms(20);
  }
  if (!r.writers.empty()) {
    r.type = r.writers.front().type;
    r.qos = r.writers.front().qos;
  } else if (const bus::TopicInfo* t = bus::find_topic(topic)) {
    r.type = std::string(t->type_name);
    r.qos = {t->qos.reliable, t->qos.transient_local, false, t->qos.depth, t->qos.deadline_ns};
    spdlog::warn("no publisher of {} seen yet on domain {}: reading with the topic table's QoS", topic, domain);
  } else {
    throw ConfigError(
        fmt::format("unknown topic '{}': no publisher on domain {} and not in the topic table "
                    "(antiswing topic list shows the topics)",
                    topic, domain));
  }
  if (!tp::descriptor_for_type(r.type))
    throw ConfigError(fmt::format("topic '{}' has type '{}', not a type of this build's idl/", topic, r.type));
  if (!o.reliability.empty()) r.qos.reliable = o.reliability == "reliable";
  if (!o.durability.empty()) r.qos.transient_local = o.durability == "transient_local";
  if (o.deadline_s) r.qos.deadline_ns = static_cast<std::int64_t>(*o.deadline_s * 1e9);
  return r;
}

/// Why a reader got no sample: the incompatible policy, no publisher, or silence.
std::string no_sample_reason(const tp::CdrReader& reader, const Resolved& r, const std::string& topic, double s) {
  const auto [count, policy] = reader.incompatible();
  if (count > 0) {
    std::string offered;
    for (const auto& w : r.writers) offered += (offered.empty() ? "" : "; ") + tp::describe_qos(w.qos);
    return fmt::format(
        "reader on {} did not match: requested QoS incompatible with the offered one, policy {} (requested [{}], "
        "offered [{}])",
        topic, policy, tp::describe_qos(r.qos), offered.empty() ? "?" : offered);
  }
  if (reader.matched_writers() == 0)
    return fmt::format("no publisher matched on {} within {} s ({} seen in discovery)", topic, s, r.writers.size());
  return fmt::format("no sample on {} within {} s ({} publisher(s) matched)", topic, s, reader.matched_writers());
}

/// Reads `topic` and calls on_sample(arrival ns, CDR) until it returns false, the duration
/// ends, SIGINT/SIGTERM, or no sample comes for timeout_s (exit 1 with the reason).
int read_loop(bus::CycloneParticipant& dp, tp::Discovery& disc, const std::string& topic,
              const tp::TopicToolConfig& cfg, const QosOverride& o, int domain, double duration_s,
              const std::function<bool(std::int64_t, std::span<const std::uint8_t>, const std::string&)>& on_sample,
              const std::function<void()>& on_period = {}) {
  const Resolved r = resolve(disc, topic, cfg.discovery_s, o, domain);
  tp::CdrReader reader(dp, topic, r.type, r.qos);
  spdlog::info("reading {} ({}) with QoS [{}]", topic, r.type, tp::describe_qos(r.qos));
  const auto start = Clock::now();
  auto last = start;
  auto next_report = start + seconds(cfg.report_period_s);
  bool mismatch_told = false;
  bool any = false;
  for (;;) {
    bool stop = false;
    const std::size_t n = reader.take([&](std::span<const std::uint8_t> cdr) {
      if (!stop && !on_sample(now_ns(), cdr, r.type)) stop = true;
    });
    const auto now = Clock::now();
    if (n > 0) {
      last = now;
      any = true;
    }
    if (stop || rt::shutdown_requested()) break;
    if (!mismatch_told && reader.incompatible().first > 0) {
      spdlog::error("{}", no_sample_reason(reader, r, topic, cfg.timeout_s));
      mismatch_told = true;
    }
    if (on_period && now >= next_report) {
      on_period();
      next_report += seconds(cfg.report_period_s);
    }
    if (duration_s > 0 && now - start >= seconds(duration_s)) break;
    if (now - last >= seconds(cfg.timeout_s)) return fail(no_sample_reason(reader, r, topic, cfg.timeout_s));
    if (n == 0) pause_ms(1);
  }
  if (!any) return fail(no_sample_reason(reader, r, topic, cfg.timeout_s));
  return rt::kExitOk;
}

int run_list(bus::CycloneParticipant& dp, const tp::TopicToolConfig& cfg, const std::string& format) {
  tp::Discovery disc(dp);
  const auto end = Clock::now() + seconds(cfg.discovery_s);
  while (Clock::now() < end && !rt::shutdown_requested()) {
    disc.poll();
    pause_ms(20);
  }
  disc.poll();
  const auto topics = tp::group_topics(disc.endpoints());
  if (format == "json") {
    out(tp::topic_list_json(topics).dump());
  } else {
    std::fputs(tp::format_topic_list(topics).c_str(), stdout);
    std::fflush(stdout);
  }
  if (topics.empty()) return fail(fmt::format("no topic seen within {} s", cfg.discovery_s));
  return rt::kExitOk;
}

/// The resolved IDL schema of `type` (idl/ found like the recorder finds it).
struct Schemas {
  rec::IdlCatalog catalog{rec::find_idl_dir("")};
  std::map<std::string, rec::IdlSchema> parsed;
  const rec::IdlSchema& of(const std::string& type) {
    auto it = parsed.find(type);
    if (it == parsed.end()) it = parsed.emplace(type, rec::IdlSchema::parse(catalog.idl_for(type))).first;
    return it->second;
  }
};

int run_echo(bus::CycloneParticipant& dp, const tp::TopicToolConfig& cfg, const std::string& topic, int count,
             const std::string& format, const QosOverride& o, int domain) {
  tp::Discovery disc(dp);
  Schemas schemas;
  int printed = 0;
  return read_loop(dp, disc, topic, cfg, o, domain, 0.0,
                   [&](std::int64_t, std::span<const std::uint8_t> cdr, const std::string& type) {
                     const auto& schema = schemas.of(type);
                     nlohmann::ordered_json j;
                     try {
                       j = tp::sample_to_json(rec::decode_cdr(schema, type, cdr), schema, type);
                     } catch (const rec::CdrError& e) {
                       spdlog::warn("{}: a sample that does not decode as {}: {}", topic, type, e.what());
                       return true;
                     }
                     if (format == "json") {
                       out(j.dump());
                     } else {
                       std::string y = "---\n" + tp::to_yaml(j);
                       y.pop_back();
                       out(y);
                     }
                     ++printed;
                     return count <= 0 || printed < count;
                   });
}

int run_hz(bus::CycloneParticipant& dp, const tp::TopicToolConfig& cfg, const std::string& topic, double duration,
           const QosOverride& o, int domain) {
  tp::Discovery disc(dp);
  tp::RateMeter meter(static_cast<std::size_t>(cfg.window));
  const int rc = read_loop(
      dp, disc, topic, cfg, o, domain, duration,
      [&](std::int64_t t, std::span<const std::uint8_t>, const std::string&) {
        meter.on_sample(t);
        return true;
      },
      [&] {
        if (meter.samples() > 1) out(topic + ": " + meter.line());
      });
  if (rc == rt::kExitOk && meter.samples() > 1) out(topic + ": " + meter.line() + "  (final)");
  return rc;
}

int run_delay(bus::CycloneParticipant& dp, const tp::TopicToolConfig& cfg, const std::string& topic, double duration,
              const QosOverride& o, int domain) {
  tp::Discovery disc(dp);
  Schemas schemas;
  tp::DelayMeter meter(static_cast<std::size_t>(cfg.window));
  const int rc = read_loop(
      dp, disc, topic, cfg, o, domain, duration,
      [&](std::int64_t t, std::span<const std::uint8_t> cdr, const std::string& type) {
        try {
          const auto s = rec::decode_cdr(schemas.of(type), type, cdr);
          const rec::CdrValue* ts = s.get("timestamp_sample");
          if (!ts) throw ConfigError(fmt::format("topic '{}' ({}) has no timestamp_sample", topic, type));
          meter.on_sample(t, ts->u64);
        } catch (const rec::CdrError& e) {
          spdlog::warn("{}: a sample that does not decode: {}", topic, e.what());
        }
        return true;
      },
      [&] {
        if (meter.samples() > 0) out(topic + ": " + meter.line());
      });
  if (rc == rt::kExitOk && meter.samples() > 0) out(topic + ": " + meter.line() + "  (final)");
  return rc;
}

tp::SafetyView view_of(const antiswing_msg_SafetyStatus& m) {
  tp::SafetyView v;
  v.state = m.state;
  v.previous_state = m.previous_state;
  v.violated_rules = m.violated_rules;
  v.cause_rules = m.cause_rules;
  v.worst_rule = m.worst_rule;
  v.worst_value = m.worst_value;
  v.worst_limit = m.worst_limit;
  v.transitions = m.transitions;
  v.non_finite_samples = m.non_finite_samples;
  v.reason = std::string(bus::get_text(m.reason));
  return v;
}

int run_safety(bus::CycloneParticipant& dp, const tp::TopicToolConfig& cfg, bool once, int count, double duration) {
  auto sub = dp.subscriber(bus::cyclone_topics::kSafetyStatus);
  if (!sub.wait_for_sample(seconds(cfg.timeout_s)))
    return fail(
        fmt::format("no safety/status within {} s (is antiswing-safety-monitor running? {} publisher(s) matched)",
                    cfg.timeout_s, sub.matched_writers()));
  std::string last;
  int printed = 0;
  const auto start = Clock::now();
  auto last_sample = Clock::now();
  for (;;) {
    const std::string d = "safety: " + tp::describe_safety(view_of(sub.latest()));
    // A change of anything but the counters is a new line.
    const std::string key = d.substr(0, d.find("; transitions"));
    if (key != last) {
      out(d);
      last = key;
      ++printed;
    }
    if (once || (count > 0 && printed >= count) || rt::shutdown_requested()) break;
    if (duration > 0 && Clock::now() - start >= seconds(duration)) break;
    if (sub.poll() > 0) {
      last_sample = Clock::now();
    } else {
      if (Clock::now() - last_sample >= seconds(cfg.timeout_s))
        return fail(fmt::format("safety/status silent for {} s", cfg.timeout_s));
      pause_ms(5);
    }
  }
  return rt::kExitOk;
}

std::uint32_t next_command_id() { return static_cast<std::uint32_t>(now_ns() / 1'000'000); }

int run_sim(bus::CycloneParticipant& dp, const tp::TopicToolConfig& cfg, const std::string& what,
            const std::string& vector_text, double push_s) {
  antiswing_msg_SimCommand m{};
  std::string detail;
  if (what == "push" || what == "wind") {
    const auto v = tp::parse_vector3(vector_text);
    if (!v)
      throw ConfigError(fmt::format(
          "{}: value '{}': expected three finite numbers, e.g. 2,0,0 (N for push, m/s for wind)", what, vector_text));
    for (int i = 0; i < 3; ++i) (what == "push" ? m.force_W : m.wind_W)[i] = (*v)[static_cast<std::size_t>(i)];
    detail = what == "push" ? fmt::format(" force_W [{}, {}, {}] N for {} s", (*v)[0], (*v)[1], (*v)[2], push_s)
                            : fmt::format(" wind_W [{}, {}, {}] m/s", (*v)[0], (*v)[1], (*v)[2]);
  }
  m.kind = what == "push" ? 0 : what == "wind" ? 1 : what == "clasp" ? 2 : 3;
  m.duration_s = what == "push" ? push_s : 0.0;
  m.command_id = next_command_id();
  m.timestamp_sample = static_cast<std::uint64_t>(now_ns());
  m.timestamp = m.timestamp_sample;
  auto pub = dp.publisher(bus::cyclone_topics::kSimCommand);
  if (!pub.wait_for_readers(1, seconds(cfg.answer_s)))
    return fail(
        fmt::format("no subscriber on sim/command within {} s (is antiswing-simulator running?)", cfg.answer_s));
  pub.publish(m);
  const bool acked = pub.flush(seconds(cfg.answer_s));
  static constexpr const char* kKind[] = {"SIM_PUSH", "SIM_WIND", "SIM_CLASP", "SIM_UNCLASP"};
  out(fmt::format("sent {}{} (command_id {}) on sim/command to {} subscriber(s), {}", kKind[m.kind], detail,
                  m.command_id, pub.matched_readers(), acked ? "acknowledged" : "NOT acknowledged"));
  return acked ? rt::kExitOk : fail(fmt::format("sim/command not acknowledged within {} s", cfg.answer_s));
}

int run_arming(bus::CycloneParticipant& dp, const tp::TopicToolConfig& cfg, const std::string& what) {
  const std::uint8_t kind = what == "arm" ? 0 : what == "disarm" ? 1 : what == "kill" ? 2 : 3;
  const int expected = what == "arm" ? 1 : what == "kill" ? 3 : 0;  // MIXER_ARMED, MIXER_KILLED, MIXER_DISARMED
  auto status = dp.subscriber(bus::cyclone_topics::kMixerStatus);
  auto safety = dp.subscriber(bus::cyclone_topics::kSafetyStatus);
  auto pub = dp.publisher(bus::cyclone_topics::kArming);
  if (!status.wait_for_sample(seconds(cfg.answer_s)))
    return fail(fmt::format("no mixer: no actuators/status within {} s (is antiswing-mixer running?)", cfg.answer_s));
  if (!pub.wait_for_readers(1, seconds(cfg.answer_s)))
    return fail(fmt::format("no subscriber on command/arming within {} s", cfg.answer_s));
  safety.poll();
  if (safety.has_sample()) out("safety: " + tp::describe_safety(view_of(safety.latest())));
  status.poll();
  const antiswing_msg_MixerStatus before = status.latest();
  out(fmt::format("mixer: {} (transitions {}, refusals {})", tp::mixer_state_name(before.state), before.transitions,
                  before.refusals));
  antiswing_msg_ArmingCommand c{};
  c.kind = kind;
  c.command_id = next_command_id();
  c.timestamp_sample = static_cast<std::uint64_t>(now_ns());
  c.timestamp = c.timestamp_sample;
  bus::set_text(c.source, "antiswing " + what);
  pub.publish(c);
  static constexpr const char* kKind[] = {"ARM_ARM", "ARM_DISARM", "ARM_KILL", "ARM_RESET"};
  out(fmt::format("sent {} (command_id {}) on command/arming to {} subscriber(s)", kKind[kind], c.command_id,
                  pub.matched_readers()));
  const auto end = Clock::now() + seconds(cfg.answer_s);
  while (Clock::now() < end) {
    if (status.poll() > 0) {
      const antiswing_msg_MixerStatus& s = status.latest();
      const std::string reason(bus::get_text(s.reason));
      if (s.refusals > before.refusals) {
        out(fmt::format("mixer refused: {} (state {})", reason, tp::mixer_state_name(s.state)));
        return kExitRefused;
      }
      if (s.transitions > before.transitions) {
        out(fmt::format("mixer: {} (was {}){}", tp::mixer_state_name(s.state), tp::mixer_state_name(s.previous_state),
                        reason.empty() ? "" : ": " + reason));
        return s.state == expected ? rt::kExitOk : kExitRefused;
      }
    }
    pause_ms(5);
  }
  return fail(fmt::format("no answer from the mixer within {} s (state still {})", cfg.answer_s,
                          tp::mixer_state_name(status.latest().state)));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"antiswing-topic: topic tools on Cyclone DDS (docs/tools.md)"};
  app.require_subcommand(1);
  app.fallthrough();
  rt::CommonArgs args;
  rt::add_common_options(app, args);
  rt::add_config_docs_flag<tp::TopicToolConfig>(app);
  std::optional<double> timeout, wait, answer;
  std::optional<int> window;
  app.add_option("--timeout", timeout, "echo/hz/delay/safety: exit 1 after this long without a sample, s")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--wait", wait, "time to wait for discovery, s")->check(CLI::Range(0.1, 60.0));
  app.add_option("--answer-timeout", answer, "commands: time for a subscriber and an answer, s")
      ->check(CLI::Range(0.1, 60.0));

  std::string topic, format = "yaml", list_format = "text", vec;
  int count = 0;
  double duration = 0.0, push_s = 0.5;
  bool once = false;
  QosOverride qos;

  auto* list = app.add_subcommand("list", "every topic seen on the domain: type, QoS, publishers, subscribers");
  list->add_option("--format", list_format, "text or json")->check(CLI::IsMember({"text", "json"}));
  auto* echo = app.add_subcommand("echo", "print the samples of a topic");
  echo->add_option("topic", topic, "topic name, e.g. vehicle/state")->required();
  echo->add_option("--count,-n", count, "stop after N samples (0: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  echo->add_option("--format", format, "yaml or json (one object per line)")->check(CLI::IsMember({"yaml", "json"}));
  add_qos_flags(echo, qos);
  auto* hz = app.add_subcommand("hz", "rate of a topic and min/max/std of its period over a window");
  hz->add_option("topic", topic, "topic name")->required();
  hz->add_option("--duration", duration, "stop after S seconds (0: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  hz->add_option("--window", window, "samples in the window")->check(CLI::Range(2, 100000));
  add_qos_flags(hz, qos);
  auto* delay = app.add_subcommand("delay", "age of the samples of a topic at arrival (now - timestamp_sample)");
  delay->add_option("topic", topic, "topic name")->required();
  delay->add_option("--duration", duration, "stop after S seconds (0: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  delay->add_option("--window", window, "samples in the window")->check(CLI::Range(2, 100000));
  add_qos_flags(delay, qos);
  auto* safety = app.add_subcommand("safety", "live safety state and its reasons (safety/status)");
  safety->add_flag("--once", once, "print the current state and exit");
  safety->add_option("--count,-n", count, "stop after N lines")->check(CLI::NonNegativeNumber);
  safety->add_option("--duration", duration, "stop after S seconds")->check(CLI::NonNegativeNumber);
  auto* push = app.add_subcommand("push", "push the payload (sim/command SIM_PUSH)");
  push->add_option("force", vec, "force on the payload in W, N: FX,FY,FZ")->required();
  push->add_option("--duration", push_s, "how long the push lasts, s")->check(CLI::Range(0.001, 60.0));
  auto* wind = app.add_subcommand("wind", "set the steady wind (sim/command SIM_WIND)");
  wind->add_option("velocity", vec, "wind velocity in W, m/s: VX,VY,VZ")->required();
  auto* clasp = app.add_subcommand("clasp", "attach the payload (sim/command SIM_CLASP)");
  auto* unclasp = app.add_subcommand("unclasp", "release the payload (sim/command SIM_UNCLASP)");
  std::vector<CLI::App*> arming;
  for (const char* a : {"arm", "disarm", "kill", "reset"})
    arming.push_back(app.add_subcommand(a, fmt::format("command/arming {}; prints the mixer's answer", a)));

  return rt::run_main("antiswing-topic", app, argc, argv, [&]() -> int {
    auto cfg = rt::load_config<tp::TopicToolConfig>(args);
    if (timeout) cfg.timeout_s = *timeout;
    if (wait) cfg.discovery_s = *wait;
    if (answer) cfg.answer_s = *answer;
    if (window) cfg.window = *window;
    if ((push->parsed() || wind->parsed()) && !tp::parse_vector3(vec))
      throw ConfigError(
          fmt::format("{}: value '{}': expected three finite numbers, e.g. 2,0,0 (N for push, m/s for wind)",
                      push->parsed() ? "push" : "wind", vec));
    bus::CycloneParticipant dp(args.domain);
    if (list->parsed()) return run_list(dp, cfg, list_format);
    if (echo->parsed()) return run_echo(dp, cfg, topic, count, format, qos, args.domain);
    if (hz->parsed()) return run_hz(dp, cfg, topic, duration, qos, args.domain);
    if (delay->parsed()) return run_delay(dp, cfg, topic, duration, qos, args.domain);
    if (safety->parsed()) return run_safety(dp, cfg, once, count, duration);
    if (push->parsed()) return run_sim(dp, cfg, "push", vec, push_s);
    if (wind->parsed()) return run_sim(dp, cfg, "wind", vec, push_s);
    if (clasp->parsed()) return run_sim(dp, cfg, "clasp", "", push_s);
    if (unclasp->parsed()) return run_sim(dp, cfg, "unclasp", "", push_s);
    for (auto* a : arming) {
      if (a->parsed()) return run_arming(dp, cfg, a->get_name());
    }
    return rt::kExitBadInput;
  });
}
