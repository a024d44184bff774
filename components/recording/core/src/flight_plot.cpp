#include "antiswing/recording/flight_plot.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "antiswing/recording/idl.hpp"

namespace antiswing::recording {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

struct Decoder {
  IdlSchema schema;
  std::string type;
};

double wrap_pi(double a) {
  a = std::fmod(a + std::numbers::pi, 2.0 * std::numbers::pi);
  if (a < 0) a += 2.0 * std::numbers::pi;
  return a - std::numbers::pi;
}

}  // namespace

FlightTrace extract_flight_trace(const McapContents& file) {
  std::map<std::uint16_t, std::string> role;  // channel -> topic of interest
  std::map<std::uint16_t, Decoder> decoders;
  for (const auto& [id, ch] : file.channels) {
    if (ch.topic != "vehicle/state" && ch.topic != "setpoint" && ch.topic != "safety/status") continue;
    const auto s = file.schemas.find(ch.schema_id);
    if (s == file.schemas.end() || s->second.encoding != "omgidl") {
      throw McapError("channel " + ch.topic + " has no omgidl schema");
    }
    try {
      decoders.emplace(id, Decoder{IdlSchema::parse(s->second.data), s->second.name});
    } catch (const IdlError& e) {
      throw McapError("schema of " + ch.topic + ": " + e.what());
    }
    role[id] = ch.topic;
  }
  bool have_state = false;
  for (const auto& [id, t] : role) have_state = have_state || t == "vehicle/state";
  if (!have_state) throw McapError("the recording has no vehicle/state channel");

  FlightTrace out;
  // First set-point (used before any is received).
  double sp[4] = {0, 0, 0, 0};
  for (const auto& m : file.messages) {
    const auto r = role.find(m.channel_id);
    if (r == role.end() || r->second != "setpoint") continue;
    try {
      const auto d = decoders.at(m.channel_id);
      const CdrSample s = decode_cdr(d.schema, d.type, m.data);
      sp[0] = s.number("p_WB[0]");
      sp[1] = s.number("p_WB[1]");
      sp[2] = s.number("p_WB[2]");
      sp[3] = s.number("psi");
      out.had_setpoint = true;
      break;
    } catch (const CdrError&) {}
  }
  bool have_t0 = false;
  std::uint64_t t0 = 0;
  std::vector<std::pair<std::uint64_t, SafetyRow>> safety_raw;
  for (const auto& m : file.messages) {
    const auto r = role.find(m.channel_id);
    if (r == role.end()) continue;
    const Decoder& d = decoders.at(m.channel_id);
    try {
      const CdrSample s = decode_cdr(d.schema, d.type, m.data);
      if (r->second == "setpoint") {
        sp[0] = s.number("p_WB[0]");
        sp[1] = s.number("p_WB[1]");
        sp[2] = s.number("p_WB[2]");
        sp[3] = s.number("psi");
      } else if (r->second == "vehicle/state") {
        const auto ts =
            static_cast<std::uint64_t>(s.get("timestamp_sample") ? s.get("timestamp_sample")->u64 : m.publish_time);
        if (!have_t0) {
          t0 = ts;
          have_t0 = true;
        }
        FlightRow row{};
        row.t = (static_cast<double>(ts) - static_cast<double>(t0)) * 1e-9;
        for (int i = 0; i < 3; ++i) row.e_p[i] = s.number("q[" + std::to_string(i) + "]") - sp[i];
        row.phi_deg = s.number("q[3]") * kDeg;
        row.theta_deg = s.number("q[4]") * kDeg;
        row.psi_err_deg = wrap_pi(s.number("q[5]") - sp[3]) * kDeg;
        row.alpha_x_deg = s.number("q[6]") * kDeg;
        row.alpha_y_deg = s.number("q[7]") * kDeg;
        out.rows.push_back(row);
      } else {
        const auto ts = s.get("timestamp_sample") ? s.get("timestamp_sample")->u64 : m.publish_time;
        const CdrValue* reason = s.get("reason");
        safety_raw.push_back({ts, SafetyRow{0, static_cast<int>(s.number("state")), reason ? reason->text : ""}});
      }
    } catch (const CdrError&) {
      ++out.undecodable;
    }
  }
  if (out.rows.empty()) throw McapError("the recording has no decodable vehicle/state message");
  for (auto& [ts, row] : safety_raw) {
    row.t = (static_cast<double>(ts) - static_cast<double>(t0)) * 1e-9;
    out.safety.push_back(row);
  }
  return out;
}

std::string flight_csv(const FlightTrace& trace) {
  std::string s = "t,ex,ey,ez,phi_deg,theta_deg,psi_err_deg,alpha_x_deg,alpha_y_deg\n";
  char line[256];
  for (const auto& r : trace.rows) {
    std::snprintf(line, sizeof line, "%.4f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.4f\n", r.t, r.e_p[0], r.e_p[1],
                  r.e_p[2], r.phi_deg, r.theta_deg, r.psi_err_deg, r.alpha_x_deg, r.alpha_y_deg);
    s += line;
  }
  return s;
}

std::string safety_csv(const FlightTrace& trace) {
  std::string s = "t,state\n";
  char line[64];
  const double t_end = trace.rows.empty() ? 0.0 : trace.rows.back().t;
  if (trace.safety.empty()) return s;
  int last = -1;
  for (const auto& r : trace.safety) {
    if (r.state == last) continue;
    std::snprintf(line, sizeof line, "%.4f,%d\n", r.t, r.state);
    s += line;
    last = r.state;
  }
  std::snprintf(line, sizeof line, "%.4f,%d\n", std::max(t_end, trace.safety.back().t), last);
  s += line;
  return s;
}

std::string flight_gnuplot_script(const std::string& title, bool have_safety) {
  std::string t = title;
  for (auto& c : t) {
    if (c == '\'') c = ' ';
  }
  std::string gp =
      "# generated by antiswing-record plot; run in this directory: gnuplot plots.gp\n"
      "set datafile separator ','\nset terminal pngcairo noenhanced size 820,680 font ',9'\nset grid\n"
      "set key off\nset xlabel 't (s)'\n";
  auto fig = [&](const std::string& file, const std::string& ttl,
                 const std::vector<std::pair<int, std::string>>& cols) {
    gp += "set output '" + file + "'\nset multiplot layout " + std::to_string(cols.size()) + ",1 title '" + ttl +
          " - " + t + "'\n";
    for (const auto& [col, label] : cols) {
      gp += "set ylabel '" + label + "'\nplot 'flight.csv' skip 1 using 1:" + std::to_string(col) +
            " with lines lw 1.4\n";
    }
    gp += "unset multiplot\n";
  };
  fig("position_error.png", "Position error", {{2, "x (m)"}, {3, "y (m)"}, {4, "z (m)"}});
  fig("attitude_error.png", "Attitude error", {{5, "phi (deg)"}, {6, "theta (deg)"}, {7, "psi (deg)"}});
  fig("swing_angles.png", "Swing angles", {{8, "alpha_x (deg)"}, {9, "alpha_y (deg)"}});
  gp +=
      "set terminal pngcairo noenhanced size 820,300 font ',9'\nset output 'safety_state.png'\n"
      "set title 'Safety state - " +
      t +
      "'\nset ylabel 'safety/status'\nset yrange [-0.5:3.5]\n"
      "set ytics ('NOMINAL' 0, 'WARNING' 1, 'FAILSAFE' 2, 'KILL' 3)\n" +
      (have_safety ? std::string("plot 'safety.csv' skip 1 using 1:2 with steps lw 2\n")
                   : std::string("set label 1 'no safety/status in the recording' at graph 0.5, 0.5 center\n"
                                 "plot [0:1] -10 notitle\n"));
  return gp;
}

}  // namespace antiswing::recording
