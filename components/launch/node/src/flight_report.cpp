#include "antiswing/launch/flight_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "antiswing/recording/idl.hpp"

namespace antiswing::launch {
namespace {

namespace rec = antiswing::recording;
constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr int kMixerArmed = 1;  // MIXER_ARMED (idl/mixer_status.idl)

struct Decoder {
  rec::IdlSchema schema;
  std::string type;
};

double wrap_pi(double a) {
  a = std::fmod(a + std::numbers::pi, 2.0 * std::numbers::pi);
  if (a < 0) a += 2.0 * std::numbers::pi;
  return a - std::numbers::pi;
}

struct StateRow {
  double t_ns;
  double q[8];
};

const char* safety_name(int s) {
  switch (s) {
    case 0: return "NOMINAL";
    case 1: return "WARNING";
    case 2: return "FAILSAFE";
    case 3: return "KILL";
    default: return "?";
  }
}

constexpr double kHealthStopping = 3.0;  // msg::HEALTH_STOPPING

const char* mixer_name(int s) {
  switch (s) {
    case 0: return "DISARMED";
    case 1: return "ARMED";
    case 2: return "FAILSAFE";
    case 3: return "KILLED";
    default: return "none";
  }
}

}  // namespace

FlightReport flight_report(const rec::McapContents& file, const FlightReportOptions& opt) {
  std::map<std::uint16_t, std::string> role;
  std::map<std::uint16_t, Decoder> decoders;
  bool have_truth = false, have_state = false;
  for (const auto& [id, ch] : file.channels) {
    if (ch.topic != "sim/ground_truth" && ch.topic != "vehicle/state" && ch.topic != "actuators/status" &&
        ch.topic != "actuators/motors" && ch.topic != "safety/status" && ch.topic != "component/status") {
      continue;
    }
    const auto s = file.schemas.find(ch.schema_id);
    if (s == file.schemas.end() || s->second.encoding != "omgidl") continue;
    try {
      decoders.emplace(id, Decoder{rec::IdlSchema::parse(s->second.data), s->second.name});
    } catch (const rec::IdlError& e) {
      throw rec::McapError("schema of " + ch.topic + ": " + e.what());
    }
    role[id] = ch.topic;
  }
  // The state source: ground truth if it carried anything, else the estimate.
  for (const auto& m : file.messages) {
    const auto r = role.find(m.channel_id);
    if (r == role.end()) continue;
    have_truth = have_truth || r->second == "sim/ground_truth";
    have_state = have_state || r->second == "vehicle/state";
  }
  if (!have_truth && !have_state)
    throw rec::McapError("the recording has no sim/ground_truth or vehicle/state message");
  FlightReport out;
  out.source = have_truth ? "sim/ground_truth" : "vehicle/state";

  std::vector<StateRow> rows;
  std::optional<double> t_arm_ns, t_end_ns;
  // The last armed motor command: a mixer stopped while ARMED (the launcher stops it first at
  // the end of a run) publishes no DISARMED status, and what the plant does after its last
  // command (rotors stop, the vehicle falls) is the shutdown, not the flight.
  std::optional<double> t_last_armed_motor_ns;
  std::optional<double> t_mixer_stopping_ns;
  std::vector<std::pair<double, SafetyEvent>> safety_raw;  // (timestamp_sample ns, event)
  int last_safety = -1;
  for (const auto& m : file.messages) {
    const auto r = role.find(m.channel_id);
    if (r == role.end()) continue;
    const Decoder& d = decoders.at(m.channel_id);
    try {
      const rec::CdrSample s = rec::decode_cdr(d.schema, d.type, m.data);
      const double ts = s.number("timestamp_sample");
      if (r->second == out.source) {
        StateRow row{.t_ns = ts, .q = {}};
        for (int i = 0; i < 8; ++i) row.q[i] = s.number(fmt::format("q[{}]", i));
        rows.push_back(row);
      } else if (r->second == "actuators/status") {
        const int state = static_cast<int>(s.number("state"));
        out.mixer_final_state = state;
        if (state == kMixerArmed && !t_arm_ns) t_arm_ns = ts;
        if (state != kMixerArmed && t_arm_ns && !t_end_ns) t_end_ns = ts;
      } else if (r->second == "actuators/motors") {
        // Its timestamp_sample is the state's it was computed from; when it was sent is `timestamp`.
        if (s.number("armed") != 0.0 && t_arm_ns && !t_end_ns) t_last_armed_motor_ns = s.number("timestamp");
      } else if (r->second == "component/status") {
        // The mixer's last heartbeat (HEALTH_STOPPING): the end of the flight where the mixer
        // drives the ESCs directly (output pwm, no actuators/motors), as in hil and vehicle.
        const rec::CdrValue* name = s.get("name");
        if (name != nullptr && name->text == "mixer" && s.number("health") == kHealthStopping && t_arm_ns &&
            !t_end_ns && !t_mixer_stopping_ns)
          t_mixer_stopping_ns = s.number("timestamp");
      } else if (r->second == "safety/status") {
        const int state = static_cast<int>(s.number("state"));
        if (state != last_safety) {
          const rec::CdrValue* reason = s.get("reason");
          safety_raw.push_back({ts, SafetyEvent{0.0, state, reason ? reason->text : ""}});
          last_safety = state;
        }
      }
    } catch (const rec::CdrError&) {
      continue;  // a sample that does not decode is skipped
    }
  }
  std::sort(rows.begin(), rows.end(), [](const StateRow& a, const StateRow& b) { return a.t_ns < b.t_ns; });
  out.armed = t_arm_ns.has_value();
  const double t0 = t_arm_ns.value_or(rows.empty() ? 0.0 : rows.front().t_ns);
  double t1 = t_end_ns.value_or(rows.empty() ? t0 : rows.back().t_ns);
  if (t_last_armed_motor_ns && *t_last_armed_motor_ns < t1) t1 = *t_last_armed_motor_ns;
  if (t_mixer_stopping_ns && *t_mixer_stopping_ns < t1) t1 = *t_mixer_stopping_ns;
  for (auto& [ts, e] : safety_raw) {
    e.t_s = (ts - t0) * 1e-9;
    out.safety.push_back(e);
    if (ts >= t0 && ts <= t1) out.worst_safety_state = std::max(out.worst_safety_state, e.state);
  }
  // The state in force when the flight started counts too.
  for (auto it = safety_raw.rbegin(); it != safety_raw.rend(); ++it) {
    if (it->first < t0) {
      out.worst_safety_state = std::max(out.worst_safety_state, it->second.state);
      break;
    }
  }
  if (!out.armed) return out;

  const double push_end = opt.push_t_s >= 0.0 ? opt.push_t_s + opt.push_duration_s : -1.0;
  double sum_p[3] = {}, sum_a[3] = {}, sum_s[2] = {};
  double last_over = -1.0;  // last flight time after the push with swing >= limit
  bool over_ever = false;
  // The swing's equilibrium in the wind: its mean over the 1 s before the push. "Damped" is
  // measured as the deviation from it, as `antiswing eval` does (tools/src/metrics.cpp).
  double ref_sum[2] = {};
  int n_ref = 0;
  for (const auto& row : rows) {
    if (row.t_ns < t0 || row.t_ns > t1) continue;
    const double t = (row.t_ns - t0) * 1e-9;
    double e[3], en = 0.0;
    for (int i = 0; i < 3; ++i) {
      e[i] = row.q[i] - opt.p_ref_W[i];
      sum_p[i] += e[i] * e[i];
      en += e[i] * e[i];
    }
    en = std::sqrt(en);
    const double att[3] = {row.q[3] * kDeg, row.q[4] * kDeg, wrap_pi(row.q[5] - opt.psi_ref) * kDeg};
    for (int i = 0; i < 3; ++i) sum_a[i] += att[i] * att[i];
    const double ax = row.q[6] * kDeg, ay = row.q[7] * kDeg;
    sum_s[0] += ax * ax;
    sum_s[1] += ay * ay;
    ++out.samples;
    if (std::isnan(out.hover_reached_s) && en < opt.hover_tolerance_m) out.hover_reached_s = t;
    if (t >= 0.5 && (opt.push_t_s < 0.0 || t <= opt.push_t_s)) {
      out.hover_max_error_m = std::isnan(out.hover_max_error_m) ? en : std::max(out.hover_max_error_m, en);
    }
    const double swing = std::hypot(ax, ay);
    if (opt.push_t_s >= 0.0 && t < opt.push_t_s && t >= opt.push_t_s - 1.0) {
      ref_sum[0] += ax;
      ref_sum[1] += ay;
      ++n_ref;
    }
    if (opt.push_t_s >= 0.0 && t >= opt.push_t_s) {
      out.peak_swing_deg = std::max(out.peak_swing_deg, swing);
      const double nr = std::max(n_ref, 1);  // samples of the pre-push mean (0: no reference, 0 deg)
      if (t >= push_end && std::hypot(ax - ref_sum[0] / nr, ay - ref_sum[1] / nr) >= opt.swing_limit_deg) {
        last_over = t;
        over_ever = true;
      }
    }
  }
  out.flight_s = (t1 - t0) * 1e-9;
  if (out.samples > 0) {
    const double n = static_cast<double>(out.samples);
    for (int i = 0; i < 3; ++i) out.rms_p_m[i] = std::sqrt(sum_p[i] / n);
    for (int i = 0; i < 3; ++i) out.rms_att_deg[i] = std::sqrt(sum_a[i] / n);
    for (int i = 0; i < 2; ++i) out.rms_swing_deg[i] = std::sqrt(sum_s[i] / n);
  }
  if (opt.push_t_s >= 0.0 && out.flight_s > push_end) {
    if (!over_ever) {
      out.swing_damped_s = 0.0;
    } else if (last_over < out.flight_s - 0.5) {  // below the limit for the last 0.5 s at least
      out.swing_damped_s = last_over - push_end;
    }
  }
  return out;
}

std::string format_report(const FlightReport& r, const FlightReportOptions& opt) {
  std::ostringstream os;
  if (!r.armed) {
    os << fmt::format("flight: the mixer never reported ARMED (last mixer state {}); no flight to report\n",
                      mixer_name(r.mixer_final_state));
    return os.str();
  }
  os << fmt::format("flight: {:.1f} s armed, {} samples of {}; mixer ended {}; worst safety state {}\n", r.flight_s,
                    r.samples, r.source, mixer_name(r.mixer_final_state), safety_name(r.worst_safety_state));
  os << "| RMS | x | y | z | phi | theta | psi | alpha_x | alpha_y |\n";
  os << "|---|---|---|---|---|---|---|---|---|\n";
  os << fmt::format(
      "| flight | {:.1f} cm | {:.1f} cm | {:.1f} cm | {:.2f} deg | {:.2f} deg | {:.2f} deg | {:.2f} deg | "
      "{:.2f} deg |\n",
      r.rms_p_m[0] * 100.0, r.rms_p_m[1] * 100.0, r.rms_p_m[2] * 100.0, r.rms_att_deg[0], r.rms_att_deg[1],
      r.rms_att_deg[2], r.rms_swing_deg[0], r.rms_swing_deg[1]);
  os << fmt::format("hover: reached at {:.2f} s (|e_p| < {} m); max |e_p| before the push {:.1f} cm\n",
                    r.hover_reached_s, opt.hover_tolerance_m, r.hover_max_error_m * 100.0);
  if (opt.push_t_s >= 0.0) {
    os << fmt::format("push at {:.2f} s: peak swing {:.1f} deg; ", opt.push_t_s, r.peak_swing_deg);
    if (std::isnan(r.swing_damped_s)) {
      os << fmt::format("not damped below {} deg by the end of the flight\n", opt.swing_limit_deg);
    } else {
      os << fmt::format("damped below {} deg {:.2f} s after the push ended\n", opt.swing_limit_deg, r.swing_damped_s);
    }
  }
  for (const auto& e : r.safety) {
    os << fmt::format("safety: {:8.2f} s {}{}{}\n", e.t_s, safety_name(e.state), e.reason.empty() ? "" : ": ",
                      e.reason);
  }
  return os.str();
}

}  // namespace antiswing::launch
