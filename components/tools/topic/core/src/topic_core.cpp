#include "antiswing/topic/topic_core.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

namespace antiswing::topic {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string deadline_text(std::int64_t ns) {
  if (ns <= 0) return "inf";
  if (ns % 1'000'000 == 0) return fmt::format("{} ms", ns / 1'000'000);
  return fmt::format("{:.3f} ms", static_cast<double>(ns) * 1e-6);
}

/// Deadline as a comparable period: infinite is the largest.
std::int64_t deadline_period(std::int64_t ns) { return ns <= 0 ? INT64_MAX : ns; }

template <class T>
void add_distinct(std::vector<T>& v, const T& x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
}

std::string yaml_scalar(const nlohmann::ordered_json& j) {
  if (j.is_string()) return nlohmann::ordered_json(j.get<std::string>()).dump();  // quoted, escaped
  if (j.is_number_float()) {
    const double d = j.get<double>();
    if (!std::isfinite(d)) return std::isnan(d) ? ".nan" : (d > 0 ? ".inf" : "-.inf");
    return fmt::format("{}", d);
  }
  return j.dump();
}

bool scalar_array(const nlohmann::ordered_json& j) {
  return j.is_array() &&
         std::all_of(j.begin(), j.end(), [](const nlohmann::ordered_json& e) { return e.is_primitive(); });
}

void yaml_into(std::ostringstream& os, const nlohmann::ordered_json& j, int indent) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if (v.is_object() || (v.is_array() && !scalar_array(v))) {
        os << pad << k << ":\n";
        yaml_into(os, v, indent + 2);
      } else if (v.is_array()) {
        os << pad << k << ": [";
        for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << yaml_scalar(v[i]);
        os << "]\n";
      } else {
        os << pad << k << ": " << yaml_scalar(v) << "\n";
      }
    }
  } else if (j.is_array()) {
    for (const auto& e : j) {
      if (e.is_primitive()) {
        os << pad << "- " << yaml_scalar(e) << "\n";
      } else if (scalar_array(e)) {
        os << pad << "- [";
        for (std::size_t i = 0; i < e.size(); ++i) os << (i ? ", " : "") << yaml_scalar(e[i]);
        os << "]\n";
      } else {
        os << pad << "-\n";
        yaml_into(os, e, indent + 2);
      }
    }
  } else {
    os << pad << yaml_scalar(j) << "\n";
  }
}

/// Splits "a.b[2][1]" into segments: names and indices.
struct PathSeg {
  std::string name;  // empty for an index segment
  std::size_t index = 0;
};
std::vector<PathSeg> split_path(const std::string& path) {
  std::vector<PathSeg> segs;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
    } else if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      segs.push_back({"", static_cast<std::size_t>(std::stoul(path.substr(i + 1, close - i - 1)))});
      i = close + 1;
    } else {
      const std::size_t end = path.find_first_of(".[", i);
      segs.push_back({path.substr(i, end == std::string::npos ? std::string::npos : end - i), 0});
      i = end == std::string::npos ? path.size() : end;
    }
  }
  return segs;
}

}  // namespace

std::string describe_qos(const EndpointQos& q) {
  return fmt::format("{} {} {} deadline {}", q.reliable ? "RELIABLE" : "BEST_EFFORT",
                     q.transient_local ? "TRANSIENT_LOCAL" : "VOLATILE",
                     q.keep_all    ? std::string("KEEP_ALL")
                     : q.depth > 0 ? fmt::format("KEEP_LAST {}", q.depth)
                                   : std::string("history not announced"),
                     deadline_text(q.deadline_ns));
}

std::optional<std::string> incompatible_policy(const EndpointQos& offered, const EndpointQos& requested) {
  if (requested.reliable && !offered.reliable) return std::string("RELIABILITY");
  if (requested.transient_local && !offered.transient_local) return std::string("DURABILITY");
  if (deadline_period(offered.deadline_ns) > deadline_period(requested.deadline_ns)) return std::string("DEADLINE");
  return std::nullopt;
}

std::vector<TopicEntry> group_topics(const std::vector<Endpoint>& endpoints) {
  std::map<std::string, TopicEntry> by_name;
  for (const auto& e : endpoints) {
    TopicEntry& t = by_name[e.topic];
    t.name = e.topic;
    add_distinct(t.types, e.type);
    if (e.writer) {
      ++t.publishers;
      add_distinct(t.writer_qos, e.qos);
    } else {
      ++t.subscribers;
      add_distinct(t.reader_qos, e.qos);
    }
  }
  std::vector<TopicEntry> out;
  out.reserve(by_name.size());
  for (auto& [name, t] : by_name) {
    for (const auto& r : t.reader_qos) {
      for (const auto& w : t.writer_qos) {
        if (const auto p = incompatible_policy(w, r))
          t.incompatible.push_back(
              fmt::format("reader [{}] cannot match writer [{}]: {}", describe_qos(r), describe_qos(w), *p));
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::string format_topic_list(const std::vector<TopicEntry>& topics) {
  std::ostringstream os;
  for (const auto& t : topics) {
    std::string types;
    for (const auto& ty : t.types) types += (types.empty() ? "" : " | ") + ty;
    os << t.name << "  " << types << "  publishers " << t.publishers << "  subscribers " << t.subscribers << "\n";
    for (const auto& q : t.writer_qos) os << "    writer QoS: " << describe_qos(q) << "\n";
    for (const auto& q : t.reader_qos) os << "    reader QoS: " << describe_qos(q) << "\n";
    if (t.types.size() > 1) os << "    TYPE CONFLICT: more than one type on this topic\n";
    for (const auto& why : t.incompatible) os << "    INCOMPATIBLE: " << why << "\n";
  }
  return os.str();
}

nlohmann::ordered_json topic_list_json(const std::vector<TopicEntry>& topics) {
  auto qos_json = [](const EndpointQos& q) {
    return nlohmann::ordered_json{{"reliability", q.reliable ? "RELIABLE" : "BEST_EFFORT"},
                                  {"durability", q.transient_local ? "TRANSIENT_LOCAL" : "VOLATILE"},
                                  {"history", q.keep_all ? "KEEP_ALL" : "KEEP_LAST"},
                                  {"depth", q.depth},
                                  {"deadline_ns", q.deadline_ns}};
  };
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (const auto& t : topics) {
    nlohmann::ordered_json w = nlohmann::ordered_json::array(), r = nlohmann::ordered_json::array();
    for (const auto& q : t.writer_qos) w.push_back(qos_json(q));
    for (const auto& q : t.reader_qos) r.push_back(qos_json(q));
    arr.push_back({{"topic", t.name},
                   {"types", t.types},
                   {"publishers", t.publishers},
                   {"subscribers", t.subscribers},
                   {"writer_qos", w},
                   {"reader_qos", r},
                   {"incompatible", t.incompatible}});
  }
  return arr;
}

void Window::add(double v) {
  values_.push_back(v);
  while (values_.size() > capacity_) values_.pop_front();
}

WindowSummary Window::summary() const {
  WindowSummary s;
  s.count = values_.size();
  if (values_.empty()) return s;
  double sum = 0.0;
  s.min = values_.front();
  s.max = values_.front();
  for (const double v : values_) {
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / static_cast<double>(s.count);
  double var = 0.0;
  for (const double v : values_) var += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(var / static_cast<double>(s.count));
  return s;
}

void RateMeter::on_sample(std::int64_t t_ns) {
  if (last_ns_ && t_ns <= *last_ns_) return;
  ++samples_;
  if (last_ns_) periods_.add(static_cast<double>(t_ns - *last_ns_) * 1e-9);
  last_ns_ = t_ns;
}

double RateMeter::rate_hz() const {
  const WindowSummary p = periods_.summary();
  return p.count == 0 || p.mean <= 0.0 ? 0.0 : 1.0 / p.mean;
}

std::string RateMeter::line() const {
  const WindowSummary p = periods_.summary();
  return fmt::format("rate {:.2f} Hz  period mean {:.2f} ms  min {:.2f} ms  max {:.2f} ms  std {:.2f} ms  window {}",
                     rate_hz(), p.mean * 1e3, p.min * 1e3, p.max * 1e3, p.stddev * 1e3, p.count);
}

void DelayMeter::on_sample(std::int64_t now_ns, std::uint64_t timestamp_sample_ns) {
  ++samples_;
  ages_.add((static_cast<double>(now_ns) - static_cast<double>(timestamp_sample_ns)) * 1e-9);
}

std::string DelayMeter::line() const {
  const WindowSummary a = ages_.summary();
  return fmt::format("delay mean {:.2f} ms  min {:.2f} ms  max {:.2f} ms  std {:.2f} ms  window {}", a.mean * 1e3,
                     a.min * 1e3, a.max * 1e3, a.stddev * 1e3, a.count);
}

nlohmann::ordered_json sample_to_json(const recording::CdrSample& sample, const recording::IdlSchema& schema,
                                      const std::string& type) {
  nlohmann::ordered_json root = nlohmann::ordered_json::object();
  const recording::IdlStruct* top = schema.find(type);
  for (const auto& [path, value] : sample.fields) {
    const std::vector<PathSeg> segs = split_path(path);
    nlohmann::ordered_json* node = &root;
    const recording::IdlStruct* st = top;
    recording::IdlPrim prim = recording::IdlPrim::kDouble;
    for (const auto& seg : segs) {
      if (seg.name.empty()) {
        if (!node->is_array()) *node = nlohmann::ordered_json::array();
        while (node->size() <= seg.index) node->push_back(nullptr);
        node = &(*node)[seg.index];
        continue;
      }
      if (!node->is_object()) *node = nlohmann::ordered_json::object();
      node = &(*node)[seg.name];
      const recording::IdlField* f = nullptr;
      if (st) {
        for (const auto& fld : st->fields) {
          if (fld.name == seg.name) f = &fld;
        }
      }
      prim = f ? f->type : recording::IdlPrim::kDouble;
      st = f && f->type == recording::IdlPrim::kStruct ? schema.find(f->struct_name) : nullptr;
    }
    using recording::IdlPrim;
    if (value.is_text) {
      *node = value.text;
    } else if (prim == IdlPrim::kDouble || prim == IdlPrim::kFloat) {
      *node = value.number;
    } else if (prim == IdlPrim::kBool) {
      *node = value.u64 != 0;
    } else if (prim == IdlPrim::kUint64) {
      *node = value.u64;
    } else if (prim == IdlPrim::kInt64) {
      *node = static_cast<std::int64_t>(value.u64);
    } else {
      *node = static_cast<std::int64_t>(value.number);
    }
  }
  return root;
}

std::string to_yaml(const nlohmann::ordered_json& j) {
  std::ostringstream os;
  yaml_into(os, j, 0);
  return os.str();
}

std::optional<std::array<double, 3>> parse_vector3(std::string_view text) {
  std::string s(text);
  std::string t;
  t.reserve(s.size());
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  s = s.substr(a, b - a);
  if (!s.empty() && s.front() == '[') {
    if (s.back() != ']') return std::nullopt;
    s = s.substr(1, s.size() - 2);
  }
  for (const char c : s) t += (c == ',') ? ' ' : c;
  std::istringstream is(t);
  std::array<double, 3> v{};
  for (double& x : v) {
    std::string tok;
    if (!(is >> tok)) return std::nullopt;
    std::size_t used = 0;
    try {
      x = std::stod(tok, &used);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    if (used != tok.size() || !std::isfinite(x)) return std::nullopt;
  }
  std::string rest;
  if (is >> rest) return std::nullopt;
  // A separator must stand between numbers: "1,,2,3" is refused.
  if (s.find(",,") != std::string::npos) return std::nullopt;
  return v;
}

std::string safety_state_name(int state) {
  static constexpr std::array<std::string_view, 4> kNames{"NOMINAL", "WARNING", "FAILSAFE", "KILL"};
  if (state >= 0 && state < static_cast<int>(kNames.size()))
    return std::string(kNames[static_cast<std::size_t>(state)]);
  return fmt::format("UNKNOWN({})", state);
}

std::string mixer_state_name(int state) {
  static constexpr std::array<std::string_view, 4> kNames{"DISARMED", "ARMED", "FAILSAFE", "KILLED"};
  if (state >= 0 && state < static_cast<int>(kNames.size()))
    return std::string(kNames[static_cast<std::size_t>(state)]);
  return fmt::format("UNKNOWN({})", state);
}

namespace {
constexpr std::array<std::string_view, 10> kRuleNames{"GEOFENCE",   "TILT",       "POSITION_ERROR", "SWING_ANGLE",
                                                      "SWING_RATE", "STALE_DATA", "LIVENESS",       "ESTIMATOR",
                                                      "NON_FINITE", "SATURATION"};
std::string rule_name(int rule) {
  if (rule >= 0 && rule < static_cast<int>(kRuleNames.size()))
    return std::string(kRuleNames[static_cast<std::size_t>(rule)]);
  return fmt::format("RULE_{}", rule);
}
}  // namespace

std::string rule_names(std::uint32_t mask) {
  std::string out;
  for (int i = 0; i < 32; ++i) {
    if (mask & (1U << i)) out += (out.empty() ? "" : ",") + rule_name(i);
  }
  return out.empty() ? "none" : out;
}

std::string describe_safety(const SafetyView& s) {
  std::string out = safety_state_name(s.state);
  if (s.transitions > 0) out += " (was " + safety_state_name(s.previous_state) + ")";
  if (s.worst_rule != 255) {
    // Rules in rad (TILT, SWING_ANGLE) and rad/s (SWING_RATE) are shown in degrees.
    const bool angle = s.worst_rule == 1 || s.worst_rule == 3;
    const bool rate = s.worst_rule == 4;
    const double k = angle || rate ? kRadToDeg : 1.0;
    const char* unit = angle                                      ? "deg"
                       : rate                                     ? "deg/s"
                       : (s.worst_rule == 0 || s.worst_rule == 2) ? "m"
                       : s.worst_rule == 5                        ? "s"
                                                                  : "";
    out += fmt::format(": {} {:.3g} {} (limit {:.3g} {})", rule_name(s.worst_rule), s.worst_value * k, unit,
                       s.worst_limit * k, unit);
  }
  out += "; violated " + rule_names(s.violated_rules) + "; cause " + rule_names(s.cause_rules);
  if (!s.reason.empty()) out += "; reason \"" + s.reason + "\"";
  out += fmt::format("; transitions {}, non-finite samples {}", s.transitions, s.non_finite_samples);
  return out;
}

}  // namespace antiswing::topic
