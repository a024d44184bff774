#include "antiswing/tools/envelope.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "antiswing/math/rotation.hpp"
#include "antiswing/simulator/sensors.hpp"
#include "antiswing/tools/graph_flight.hpp"
#include "antiswing/tools/metrics.hpp"

namespace antiswing::tools {

void visit_config(config::Visitor& v, EnvelopeRanges& c) {
  using config::field;
  auto r = [&](const char* key, std::array<double, 2>& a, const char* unit, double lo, double hi, const char* d) {
    field(v, key, a, {.unit = unit, .min = lo, .max = hi, .description = d});
  };
  r("payload_mass", c.payload_mass, "kg", 0.0, 10.0, "payload mass range (classes with a payload)");
  r("cable_length", c.cable_length, "m", 0.05, 10.0, "cable length range");
  r("vehicle_mass_scale", c.vehicle_mass_scale, "-", 0.1, 10.0, "factor on the nominal vehicle mass");
  r("inertia_scale", c.inertia_scale, "-", 0.1, 10.0, "factor on each nominal inertia");
  r("rotor_time_constant", c.rotor_time_constant, "s", 0.001, 1.0, "rotor lag range");
  r("imu_latency", c.imu_latency, "s", 0.0, 1.0, "IMU latency range");
  r("swing_latency", c.swing_latency, "s", 0.0, 1.0, "swing-sensor latency range");
  r("mocap_latency", c.mocap_latency, "s", 0.0, 1.0, "mocap latency range");
  r("command_latency", c.command_latency, "s", 0.0, 1.0, "command-path latency range (before extra periods)");
  r("extra_periods", c.extra_periods, "periods", 0.0, 100.0, "extra control periods of command delay (integer)");
  r("mocap_dropout", c.mocap_dropout, "-", 0.0, 1.0, "per-frame dropout probability");
  r("mocap_burst_probability", c.mocap_burst_probability, "-", 0.0, 1.0, "per-frame burst start probability");
  field(v, "mocap_burst_frames", c.mocap_burst_frames,
        {.unit = "frames", .min = 0, .max = 100000, .description = "longest burst of lost frames"});
  r("wind_speed", c.wind_speed, "m/s", 0.0, 50.0, "steady horizontal wind, any direction");
  r("turbulence", c.turbulence, "m/s", 0.0, 10.0, "turbulence std per axis");
  r("push_impulse", c.push_impulse, "N s", 0.0, 10.0, "impulse of each push on the payload");
  r("push_duration", c.push_duration, "s", 0.01, 5.0, "duration of each push");
  field(v, "push_max_dv", c.push_max_dv,
        {.unit = "m/s",
         .min = 0.0,
         .max = 100.0,
         .description = "cap of a push's impulse: at most push_max_dv * sqrt(cable / push_reference_cable) * payload "
                        "mass (0: no cap)"});
  field(v, "push_reference_cable", c.push_reference_cable,
        {.unit = "m",
         .min = 0.05,
         .max = 10.0,
         .description = "cable length at which push_max_dv applies unscaled (the thesis's 0.6 m)"});
  r("gust_peak", c.gust_peak, "m/s", 0.0, 50.0, "gust peak air velocity");
  r("gust_duration", c.gust_duration, "s", 0.05, 20.0, "gust duration");
  field(v, "rates_hz", c.rates_hz,
        {.unit = "Hz", .min = 10.0, .max = 5000.0, .description = "control rates, one drawn per case"});
}

void visit_config(config::Visitor& v, EnvelopeClasses& c) {
  using config::field;
  const config::Meta w{.unit = "-", .min = 0.0, .max = 1e6, .description = "relative frequency of the class"};
  field(v, "hover_empty", c.hover_empty, w);
  field(v, "clasp", c.clasp, w);
  field(v, "unclasp", c.unclasp, w);
  field(v, "pushes", c.pushes, w);
  field(v, "gust", c.gust, w);
  field(v, "hover_empty_duration", c.hover_empty_duration,
        {.unit = "s", .min = 1.0, .max = 3600.0, .description = "duration of a hover without payload"});
  field(v, "settle_window", c.settle_window,
        {.unit = "s", .min = 2.0, .max = 600.0, .description = "time flown after the last disturbance"});
}

void visit_config(config::Visitor& v, EnvelopeConfig& c) {
  using config::field;
  field(v, "name", c.name, "envelope name (reports)");
  field(v, "description", c.description, "what it covers");
  field(v, "evaluation", c.evaluation, "true: evaluation envelope; false: tuning only");
  field(v, "vehicle", c.vehicle, "nominal vehicle file, relative to the repository root");
  field(v, "first_seed", c.first_seed, {.description = "case k uses seed first_seed + k"});
  field(v, "cases", c.cases, {.unit = "-", .min = 1, .max = 1000000, .description = "number of cases"});
  field(v, "sim_rate_hz", c.sim_rate_hz, {.unit = "Hz", .min = 100.0, .max = 100000.0, .description = "plant rate"});
  field(v, "corner_every", c.corner_every,
        {.unit = "-",
         .min = 0,
         .max = 1000000,
         .description = "every N-th case is a delay corner (lowest rate, largest latencies and extra periods, slowest "
                        "rotors, lightest vehicle and inertia; disturbances drawn as usual); 0: none"});
  field(v, "corner_depth", c.corner_depth,
        {.unit = "-",
         .min = 0.0,
         .max = 1.0,
         .description = "how far a corner moves from its draw towards the slow, late, light end (latencies, "
                        "rotor lag, mass, inertia: drawn + depth (end - drawn); the rate is the lowest); 1: the end"});
  field(v, "swing_corner_every", c.swing_corner_every,
        {.unit = "-",
         .min = 0,
         .max = 1000000,
         .description = "every N-th case is a swing corner (shortest cable, heaviest payload, lightest vehicle, "
                        "corner_depth of the way, set before the disturbances are drawn); 0: none"});
  field(v, "ranges", c.ranges, "parameter and disturbance ranges");
  field(v, "classes", c.classes, "disturbance sequences");
}

namespace {

struct Draw {
  std::mt19937_64 rng;
  double u(const std::array<double, 2>& r) { return std::uniform_real_distribution<double>(r[0], r[1])(rng); }
  double u(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  Vector3d horizontal(double magnitude) {
    const double a = u(0.0, 2.0 * M_PI);
    return {magnitude * std::cos(a), magnitude * std::sin(a), 0.0};
  }
};

/// A push on the payload of mass `m_payload` (kg) on a cable of `cable` (m), its impulse
/// capped (push_max_dv, push_reference_cable).
sim::TimelineEvent push_event(Draw& d, const EnvelopeRanges& r, double t, double m_payload, double cable) {
  sim::TimelineEvent e;
  e.kind = sim::EventKind::kPush;
  e.t = t;
  e.duration = d.u(r.push_duration);
  double impulse = d.u(r.push_impulse);
  if (r.push_max_dv > 0.0)
    impulse = std::min(impulse, r.push_max_dv * std::sqrt(cable / r.push_reference_cable) * m_payload);
  const Vector3d f = d.horizontal(impulse / e.duration);
  e.force = {f.x(), f.y(), f.z()};
  return e;
}

sim::TimelineEvent gust_event(Draw& d, const EnvelopeRanges& r, double t) {
  sim::TimelineEvent e;
  e.kind = sim::EventKind::kGust;
  e.t = t;
  e.duration = d.u(r.gust_duration);
  const Vector3d w = d.horizontal(d.u(r.gust_peak));
  e.wind = {w.x(), w.y(), w.z()};
  return e;
}

/// A corner's value: `depth` (0..1) of the way from the draw to the range's end (1: the end itself).
double toward(double drawn, double end, double depth) { return depth >= 1.0 ? end : drawn + depth * (end - drawn); }

/// Case `index` (0-based) is the every-th of its kind (index + 1 divisible by it); 0: none.
bool every_nth(int index, int every) { return every > 0 && (index + 1) % every == 0; }

double end_of(const sim::TimelineEvent& e) {
  return (e.kind == sim::EventKind::kClasp || e.kind == sim::EventKind::kUnclasp) ? e.t : e.t + e.duration;
}

}  // namespace

EnvelopeCase draw_case(const EnvelopeConfig& env, const sim::VehicleParams& nominal, int index) {
  const EnvelopeRanges& r = env.ranges;
  EnvelopeCase c;
  c.index = index;
  c.seed = env.first_seed + static_cast<std::uint64_t>(index);
  Draw d{std::mt19937_64(sim::derive_seed(c.seed, 99))};

  // Class.
  const EnvelopeClasses& k = env.classes;
  const std::vector<std::pair<std::string, double>> kinds{{"hover_empty", k.hover_empty},
                                                          {"clasp", k.clasp},
                                                          {"unclasp", k.unclasp},
                                                          {"pushes", k.pushes},
                                                          {"gust", k.gust}};
  double total = 0.0;
  for (const auto& [n, w] : kinds) total += w;
  double pick = d.u(0.0, total);
  c.kind = kinds.back().first;
  for (const auto& [n, w] : kinds) {
    if (pick < w) {
      c.kind = n;
      break;
    }
    pick -= w;
  }

  // Plant.
  sim::VehicleParams p = nominal;
  p.mass_vehicle = nominal.mass_vehicle * d.u(r.vehicle_mass_scale);
  for (auto& j : p.inertia) j *= d.u(r.inertia_scale);
  p.rotor_time_constant = d.u(r.rotor_time_constant);
  p.mass_payload = d.u(r.payload_mass);
  p.cable_length = d.u(r.cable_length);
  p.mass_payload = std::max(p.mass_payload, 1e-3);
  // A swing corner: set before the disturbances are drawn (their push cap is this plant's); no
  // draw is skipped, so the other draws stay as they were.
  const auto to_end = [&env](double drawn, double end) { return toward(drawn, end, env.corner_depth); };
  if (every_nth(index, env.swing_corner_every)) {
    c.swing_corner = true;
    p.mass_payload = to_end(p.mass_payload, r.payload_mass[1]);
    p.cable_length = to_end(p.cable_length, r.cable_length[0]);
    p.mass_vehicle = to_end(p.mass_vehicle, nominal.mass_vehicle * r.vehicle_mass_scale[0]);
  }
  c.vehicle = p;

  // Rate and delays.
  c.rate_hz = r.rates_hz.empty()
                  ? 250.0
                  : r.rates_hz[static_cast<std::size_t>(d.u(0.0, 1.0) * r.rates_hz.size()) % r.rates_hz.size()];
  sim::Scenario& s = c.scenario;
  s.name = fmt::format("{}#{}", env.name, index);
  s.evaluation = env.evaluation;
  s.vehicle = env.vehicle;
  s.sim_rate_hz = env.sim_rate_hz;
  s.seed = c.seed;
  s.sensors.imu.latency = d.u(r.imu_latency);
  s.sensors.swing.latency = d.u(r.swing_latency);
  s.sensors.mocap.latency = d.u(r.mocap_latency);
  s.sensors.mocap.dropout_probability = d.u(r.mocap_dropout);
  s.sensors.mocap.burst_probability = d.u(r.mocap_burst_probability);
  s.sensors.mocap.burst_frames = r.mocap_burst_frames;
  const double extra = std::floor(d.u(r.extra_periods[0], r.extra_periods[1] + 1.0 - 1e-9));
  s.command_latency = d.u(r.command_latency) + extra / c.rate_hz;

  // Wind from t = 0.
  sim::TimelineEvent wind;
  wind.kind = sim::EventKind::kWind;
  const Vector3d w = d.horizontal(d.u(r.wind_speed));
  wind.wind = {w.x(), w.y(), w.z()};
  wind.turbulence_std = d.u(r.turbulence);
  s.events.push_back(wind);

  // Sequence.
  double t_end = 0.0;
  if (c.kind == "hover_empty") {
    s.payload_attached = false;
    s.events.push_back(gust_event(d, r, d.u(5.0, 0.5 * k.hover_empty_duration)));
    c.payload_at_end = false;
  } else if (c.kind == "clasp") {
    s.payload_attached = false;
    sim::TimelineEvent e;
    e.kind = sim::EventKind::kClasp;
    e.t = d.u(2.0, 4.0);
    s.events.push_back(e);
    if (d.u(0.0, 1.0) < 0.5) s.events.push_back(push_event(d, r, e.t + d.u(2.0, 4.0), p.mass_payload, p.cable_length));
  } else if (c.kind == "unclasp") {
    s.payload_attached = true;
    const sim::TimelineEvent push = push_event(d, r, d.u(1.5, 3.0), p.mass_payload, p.cable_length);
    s.events.push_back(push);
    sim::TimelineEvent e;
    e.kind = sim::EventKind::kUnclasp;
    e.t = push.t + push.duration + d.u(0.0, 2.2);  // any phase: the swing period is 1.1-2.2 s
    s.events.push_back(e);
    c.payload_at_end = false;
  } else if (c.kind == "pushes") {
    s.payload_attached = true;
    const int n = 1 + static_cast<int>(d.u(0.0, 3.0));
    double t = d.u(1.5, 3.0);
    for (int i = 0; i < n; ++i) {
      const sim::TimelineEvent e = push_event(d, r, t, p.mass_payload, p.cable_length);
      s.events.push_back(e);
      t = e.t + e.duration + d.u(0.3, 4.0);
    }
  } else {  // gust
    s.payload_attached = true;
    const sim::TimelineEvent g = gust_event(d, r, d.u(2.0, 5.0));
    s.events.push_back(g);
    if (d.u(0.0, 1.0) < 0.5)
      s.events.push_back(push_event(d, r, g.t + d.u(0.0, g.duration + 2.0), p.mass_payload, p.cable_length));
  }
  for (const auto& e : s.events)
    if (is_disturbance(e)) t_end = std::max(t_end, end_of(e));
  c.t_last_end = t_end;
  s.duration = c.kind == "hover_empty" ? k.hover_empty_duration : t_end + k.settle_window;

  // A delay corner: set after every draw, so that the other cases' draws stay as they were.
  if (every_nth(index, env.corner_every)) {
    c.corner = true;
    if (!r.rates_hz.empty()) c.rate_hz = *std::min_element(r.rates_hz.begin(), r.rates_hz.end());
    p.mass_vehicle = to_end(p.mass_vehicle, nominal.mass_vehicle * r.vehicle_mass_scale[0]);
    for (std::size_t i = 0; i < p.inertia.size(); ++i)
      p.inertia[i] = to_end(p.inertia[i], nominal.inertia[i] * r.inertia_scale[0]);
    p.rotor_time_constant = to_end(p.rotor_time_constant, r.rotor_time_constant[1]);
    c.vehicle = p;
    s.sensors.imu.latency = to_end(s.sensors.imu.latency, r.imu_latency[1]);
    s.sensors.swing.latency = to_end(s.sensors.swing.latency, r.swing_latency[1]);
    s.sensors.mocap.latency = to_end(s.sensors.mocap.latency, r.mocap_latency[1]);
    s.command_latency = to_end(s.command_latency, r.command_latency[1] + r.extra_periods[1] / c.rate_hz);
  }

  c.summary = fmt::format(
      "{}{} rate {:.0f} Hz, payload {}, L {:.2f} m, M_q {:.2f} kg, T_m {:.0f} ms, lat imu/swing/mocap/cmd "
      "{:.0f}/{:.0f}/{:.0f}/{:.1f} ms, wind {:.1f} m/s",
      std::string(c.corner ? "corner " : "") + (c.swing_corner ? "swing corner " : ""), c.kind, c.rate_hz,
      s.payload_attached || c.kind == "clasp" ? fmt::format("{:.2f} kg", p.mass_payload) : "none", p.cable_length,
      p.mass_vehicle, 1e3 * p.rotor_time_constant, 1e3 * s.sensors.imu.latency, 1e3 * s.sensors.swing.latency,
      1e3 * s.sensors.mocap.latency, 1e3 * s.command_latency, w.norm());
  return c;
}

namespace {
/// Mean of a (t, swing) history over its last 1 s before T (zero if it has none there).
Vector2d final_mean(const std::vector<std::pair<double, Vector2d>>& h, double T) {
  Vector2d ref = Vector2d::Zero();
  int n = 0;
  for (const auto& [t, a] : h)
    if (t >= T - 1.0) {
      ref += a;
      ++n;
    }
  return n > 0 ? Vector2d(ref / n) : ref;
}
}  // namespace

CaseMetrics run_case(const EnvelopeCase& c, const std::string& name, const control::ControllerConfig& cfg,
                     const RunOptions& run, std::vector<TraceRow>* trace) {
  CaseMetrics m;
  RunOptions ro;
  ro.root = run.root;
  ro.graph = run.graph;
  ro.mcap = run.mcap;
  double next_trace = 0.0;
  GraphFlight loop(c.vehicle, c.scenario, name, cfg, c.seed, c.rate_hz, ro);
  const Setpoint sp = loop.setpoint();
  double t_last_start = 0.0;
  for (const auto& e : c.scenario.events)
    if (is_disturbance(e)) t_last_start = std::max(t_last_start, e.t);
  const double T = c.scenario.duration;
  // Swing history after the last disturbance, for settling against the final mean, and the
  // case's wind floor beside it.
  std::vector<std::pair<double, Vector2d>> swing, floor_h;
  std::optional<WindFloor> wind_floor;
  if (c.payload_at_end) wind_floor.emplace(c.vehicle.mass_payload, c.vehicle.cable_length, c.vehicle.drag_quad_payload);
  double t_prev = 0.0;
  std::array<double, 3> s_pos{}, s_att{};
  std::array<double, 2> s_sw{};
  double s_eff = 0.0;
  std::uint64_t n = 0;
  while (!loop.done()) {
    loop.step();
    if (!loop.not_armed().empty()) {
      m.diverged = true;
      m.t_diverged = 0.0;
      m.reason = loop.not_armed();
      break;
    }
    const double t = loop.time();
    const State8& x = loop.truth();
    std::string why = divergence_reason(x);
    const Errors e = errors(x, sp);
    if (why.empty() && e.e_p.norm() > 5.0) why = "position lost (> 5 m)";
    if (!why.empty()) {
      if (!loop.failsafe_reason().empty()) why += " after a failsafe landing: " + loop.failsafe_reason();
      m.diverged = true;
      m.t_diverged = t;
      m.reason = why;
      break;
    }
    for (int i = 0; i < 3; ++i) {
      s_pos[static_cast<std::size_t>(i)] += e.e_p(i) * e.e_p(i);
      s_att[static_cast<std::size_t>(i)] += e.att(i) * e.att(i);
    }
    for (int i = 0; i < 2; ++i) s_sw[static_cast<std::size_t>(i)] += e.swing(i) * e.swing(i);
    s_eff += (loop.rotor_speeds() - loop.hover_rotor_speeds()).squaredNorm() / 4.0;
    ++n;
    const double tilt = std::acos(std::clamp(std::cos(x.q(idx::kPhi)) * std::cos(x.q(idx::kTheta)), -1.0, 1.0));
    m.max_tilt_deg = std::max(m.max_tilt_deg, tilt * math::kRadToDeg);
    m.altitude_loss = std::max(m.altitude_loss, -e.e_p.z());
    m.max_pos_err = std::max(m.max_pos_err, e.e_p.norm());
    if (t >= t_last_start) m.peak_swing_deg = std::max(m.peak_swing_deg, e.swing.norm() * math::kRadToDeg);
    if (t >= c.t_last_end) swing.emplace_back(t, e.swing);
    if (wind_floor) {
      const Vector2d f = wind_floor->step(t - t_prev, loop.wind_W());
      if (t >= c.t_last_end) floor_h.emplace_back(t, f);
    }
    t_prev = t;
    const auto st = loop.controller_status();
    for (double k : st.kappa_hat) m.max_kappa = std::max(m.max_kappa, k);
    if (trace != nullptr && t >= next_trace - 1e-9) {
      next_trace += 1.0 / run.trace_rate_hz;
      trace->push_back(trace_row(loop, t, e));
    }
  }
  const double N = std::max<double>(1.0, static_cast<double>(n));
  for (std::size_t i = 0; i < 3; ++i) {
    m.rms_pos[i] = std::sqrt(s_pos[i] / N);
    m.rms_att_deg[i] = std::sqrt(s_att[i] / N) * math::kRadToDeg;
  }
  for (std::size_t i = 0; i < 2; ++i) m.rms_swing_deg[i] = std::sqrt(s_sw[i] / N) * math::kRadToDeg;
  m.effort = std::sqrt(s_eff / N);
  m.has_swing = c.payload_at_end;
  if (!m.diverged && m.has_swing && !swing.empty()) {
    const Vector2d ref = final_mean(swing, T);
    double last_above = c.t_last_end;
    for (const auto& [t, a] : swing)
      if ((a - ref).norm() * math::kRadToDeg > kSettleDeg) last_above = t;
    if (last_above < T - 1.0) m.settling = last_above - c.t_last_end;
    const Vector2d floor_ref = final_mean(floor_h, T);
    m.wind_floor_deg = 0.0;
    for (const auto& [t, f] : floor_h)
      if (t >= c.t_last_end + kSettleGoal)
        m.wind_floor_deg = std::max(m.wind_floor_deg, (f - floor_ref).norm() * math::kRadToDeg);
  }
  return m;
}

bool wind_bound(const CaseMetrics& m) { return m.wind_floor_deg > kSettleDeg; }

namespace {
/// Effort scale of the case cost, rad/s RMS rotor-speed deviation: a limit cycle of the
/// attitude loop behind the delays (hundreds of rad/s) costs as much as a diverged axis of
/// RMS, a calm hover (~5-20 rad/s) almost nothing.
constexpr double kEffortScale = 50.0;
/// Settling terms: the product's goal is the swing below 2 deg within kSettleGoal after the
/// last disturbance (issue 11). Each second of settling costs as much as 5 cm of RMS position
/// error, and missing the goal costs kSettleMissed more: with the first weights (settling/2 s,
/// swing RMS/5 deg) the search bought robustness with an underdamped swing (0 of 20
/// hover_push_wind flights settled).
constexpr double kSettleCap = 8.0;      ///< s, also the value of "not settled"
constexpr double kSettleScale = 1.0;    ///< s
constexpr double kSettleMissed = 4.0;   ///< cost units
constexpr double kSwingRmsScale = 2.5;  ///< deg
}  // namespace

double case_cost(const CaseMetrics& m, const EnvelopeCase& c) {
  const double T = c.scenario.duration;
  if (m.diverged) return 200.0 + 100.0 * (1.0 - std::min(1.0, m.t_diverged / T));
  auto norm = [](const auto& a) {
    double s = 0.0;
    for (double v : a) s += v * v;
    return std::sqrt(s);
  };
  double settle = 0.0;
  if (m.has_swing) {
    const double ts = std::isfinite(m.settling) ? std::min(m.settling, kSettleCap) : kSettleCap;
    settle = ts / kSettleScale + (ts > kSettleGoal ? kSettleMissed : 0.0);
  }
  const double cost = norm(m.rms_pos) / 0.05 + norm(m.rms_att_deg) / 5.0 + norm(m.rms_swing_deg) / kSwingRmsScale +
                      settle + m.max_tilt_deg / 30.0 + m.altitude_loss / 0.1 + m.effort / kEffortScale;
  return std::isfinite(cost) ? cost : 1e3;
}

std::string case_cost_formula() {
  return fmt::format(
      "||rms pos||/0.05 m + ||rms att||/5 deg + ||rms swing||/{:g} deg + min(settling, {:g} s)/{:g} s + {:g} if "
      "settling > {:g} s (not settled: {:g} s; no payload: 0) + max tilt/30 deg + altitude loss/0.1 m + effort/{:g} "
      "rad/s; diverged 200..300",
      kSwingRmsScale, kSettleCap, kSettleScale, kSettleMissed, kSettleGoal, kSettleCap, kEffortScale);
}

namespace {

/// q-quantile (0..1) of v (nearest rank), with the index of that element in `idx`.
std::pair<double, int> quantile(std::vector<std::pair<double, int>> v, double q) {
  if (v.empty()) return {std::nan(""), -1};
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::clamp(std::ceil(q * v.size()) - 1.0, 0.0, v.size() - 1.0));
  return v[k];
}

/// Settled within the goal: below kSettleDeg within kSettleGoal after the last disturbance.
bool settled_in_goal(const CaseMetrics& m) { return std::isfinite(m.settling) && m.settling <= kSettleGoal; }

/// Seeds as a table cell: the first `shown` space-separated, then "+N" for the rest; "-" if none.
std::string seed_cell(const std::vector<std::uint64_t>& v, std::size_t shown) {
  shown = std::min(v.size(), shown);
  std::string cell = fmt::format("{}", fmt::join(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(shown), " "));
  if (v.size() > shown) cell += fmt::format(" +{}", v.size() - shown);
  return cell.empty() ? std::string("-") : cell;
}

/// Diverged / cases, settled within kSettleGoal / cases with a payload at the end, summed case
/// cost: the counts of the main table and one cell of the per-class and per-range tables.
struct Tally {
  int cases = 0, diverged = 0, with_swing = 0, settled = 0;
  double cost = 0.0;
  void add(const CaseMetrics& m, const EnvelopeCase& c) {
    ++cases;
    cost += case_cost(m, c);
    if (m.diverged) {
      ++diverged;
    } else if (m.has_swing) {
      ++with_swing;
      if (settled_in_goal(m)) ++settled;
    }
  }
};

/// A table with a column per label; `bin(case)` is its column (outside [0, labels): left out).
void tally_table(std::ostringstream& o, const std::vector<std::string>& labels, const std::vector<EnvelopeCase>& cases,
                 const std::vector<std::pair<std::string, std::vector<CaseMetrics>>>& results,
                 const std::function<int(const EnvelopeCase&)>& bin, bool with_cost = false) {
  o << "| controller |";
  for (const auto& l : labels) o << " " << l << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < labels.size(); ++i) o << "---|";
  o << "\n";
  for (const auto& [name, ms] : results) {
    std::vector<Tally> t(labels.size());
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const int b = bin(cases[i]);
      if (b >= 0 && b < static_cast<int>(t.size())) t[static_cast<std::size_t>(b)].add(ms[i], cases[i]);
    }
    o << "| " << name << " |";
    for (const auto& x : t) {
      o << fmt::format(" {}/{}, {}/{}", x.diverged, x.cases, x.settled, x.with_swing);
      if (with_cost) o << fmt::format(", {:.2f}", x.cost / std::max(1, x.cases));
      o << " |";
    }
    o << "\n";
  }
}

/// `n` equal bins of the range [lo, hi] (the last one closed), labelled with `label_fmt`.
struct RangeBins {
  std::vector<std::string> labels;
  std::function<int(double)> bin;
};
RangeBins range_bins(const std::array<double, 2>& range, int n, const char* label_fmt) {
  RangeBins b;
  b.labels.reserve(static_cast<std::size_t>(n));
  const double lo = range[0], w = (range[1] - range[0]) / n;
  for (int i = 0; i < n; ++i) b.labels.push_back(fmt::format(fmt::runtime(label_fmt), lo + i * w, lo + (i + 1) * w));
  b.bin = [lo, w, n](double v) {
    if (!(w > 0.0)) return 0;
    return std::clamp(static_cast<int>(std::floor((v - lo) / w)), 0, n - 1);
  };
  return b;
}

/// Why the misses: settled within kSettleGoal by the swing's peak after the last disturbance (a
/// property of the flight, so per controller), over the cases with a payload at the end that did
/// not diverge; and the seeds that did not settle, per bin.
void swing_peak_tables(std::ostringstream& o, const std::vector<EnvelopeCase>& cases,
                       const std::vector<std::pair<std::string, std::vector<CaseMetrics>>>& results) {
  static constexpr std::array<double, 7> kEdges{
      0.0, 5.0, 10.0, 20.0, 30.0, 45.0, std::numeric_limits<double>::infinity()};
  static constexpr std::size_t kBins = kEdges.size() - 1;
  static constexpr std::size_t kSeedsShown = 12;
  const auto label = [](std::size_t b) {
    return std::isinf(kEdges[b + 1]) ? fmt::format("{:g} deg and more", kEdges[b])
                                     : fmt::format("{:g}-{:g} deg", kEdges[b], kEdges[b + 1]);
  };
  std::string head = "| controller |", rule = "|---|";
  for (std::size_t b = 0; b < kBins; ++b) {
    head += " " + label(b) + " |";
    rule += "---|";
  }
  std::string counts, seeds;
  for (const auto& [name, ms] : results) {
    std::array<int, kBins> n{}, ok{};
    std::array<std::vector<std::uint64_t>, kBins> missed;
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const CaseMetrics& m = ms[i];
      if (m.diverged || !m.has_swing) continue;
      std::size_t b = 0;
      while (b + 1 < kBins && m.peak_swing_deg >= kEdges[b + 1]) ++b;
      ++n[b];
      if (settled_in_goal(m)) ++ok[b];
      else missed[b].push_back(cases[i].seed);
    }
    counts += "| " + name + " |";
    seeds += "| " + name + " |";
    for (std::size_t b = 0; b < kBins; ++b) {
      counts += fmt::format(" {}/{} |", ok[b], n[b]);
      seeds += " " + seed_cell(missed[b], kSeedsShown) + " |";
    }
    counts += "\n";
    seeds += "\n";
  }
  o << "\nBy the swing's peak after the last disturbance (cases with a payload at the end that did not diverge): "
       "settled within 3 s / cases:\n\n"
    << head << "\n"
    << rule << "\n"
    << counts;
  o << "\nThe seeds that did not settle within 3 s, by the same peak (at most " << kSeedsShown
    << " per cell, +N more):\n\n"
    << head << "\n"
    << rule << "\n"
    << seeds;
}

/// The misses the air explains: per controller, settled within kSettleGoal / cases among the
/// wind-bound cases (wind_bound) and among the others, over the cases with a payload at the end
/// that did not diverge, and the seeds of the others that did not settle; then when those others
/// settle (3-4, 4-6, 6-10, 10 s and more, never): near misses against swings the law leaves.
void wind_floor_table(std::ostringstream& o, const std::vector<EnvelopeCase>& cases,
                      const std::vector<std::pair<std::string, std::vector<CaseMetrics>>>& results) {
  static constexpr std::size_t kSeedsShown = 24;
  static constexpr std::array<double, 4> kLate{kSettleGoal, 4.0, 6.0, 10.0};  // bin edges, s
  std::string late;
  o << "\nWind-bound cases: the air alone moves a payload hung from a point held still, its swing critically "
       "damped, more than 2 deg from its final mean after 3 s (the wind floor, docs/eval.md); cases with a payload "
       "at the end that did not diverge, settled within 3 s / cases:\n\n"
       "| controller | wind-bound | not wind-bound | not wind-bound, not settled (seeds) |\n|---|---|---|---|\n";
  for (const auto& [name, ms] : results) {
    int nw = 0, okw = 0, nr = 0, okr = 0;
    std::vector<std::uint64_t> missed;
    std::array<int, kLate.size() + 1> when{};  // the last bin: never settled
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const CaseMetrics& m = ms[i];
      if (m.diverged || !m.has_swing) continue;
      const bool ok = settled_in_goal(m);
      if (wind_bound(m)) {
        ++nw;
        okw += ok ? 1 : 0;
        continue;
      }
      ++nr;
      if (ok) {
        ++okr;
        continue;
      }
      missed.push_back(cases[i].seed);
      std::size_t b = kLate.size();
      if (std::isfinite(m.settling)) {
        b = 0;
        while (b + 1 < kLate.size() && m.settling >= kLate[b + 1]) ++b;
      }
      ++when[b];
    }
    late += fmt::format("| {} | {} |\n", name, fmt::join(when, " | "));
    o << fmt::format("| {} | {}/{} | {}/{} | {} |\n", name, okw, nw, okr, nr, seed_cell(missed, kSeedsShown));
  }
  o << "\nWhen the misses that are not wind-bound settle, s after the last disturbance (cases):\n\n"
       "| controller | 3-4 s | 4-6 s | 6-10 s | 10 s and more | never |\n|---|---|---|---|---|---|\n"
    << late;
}

}  // namespace

std::string envelope_report(const EnvelopeConfig& env, const std::vector<EnvelopeCase>& cases,
                            const std::vector<std::pair<std::string, std::vector<CaseMetrics>>>& results) {
  std::ostringstream o;
  std::map<std::string, int> per_kind;
  for (const auto& c : cases) ++per_kind[c.kind];
  o << fmt::format("Envelope '{}' ({}), {} cases, seeds {}..{}:", env.name, env.evaluation ? "evaluation" : "TUNING",
                   cases.size(), env.first_seed, env.first_seed + cases.size() - 1);
  for (const auto& [k, n] : per_kind) o << fmt::format(" {} {}", k, n);
  o << "\n\n";
  o << "| controller | diverged | tilt max (deg) [seed] | tilt p95 / p99 | altitude loss max (m) [seed] | alt p95 | "
       "swing peak max (deg) [seed] | swing p95 | settled <2 deg in 3 s | settling p95 (s) | worst settling (s) [seed] "
       "| "
       "effort (rad/s) | max kappa_hat |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, ms] : results) {
    std::vector<std::pair<double, int>> tilt, alt, peak, settle;
    std::vector<int> div;
    Tally all;
    double eff = 0.0, kmax = 0.0;
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const auto& m = ms[i];
      const int seed = static_cast<int>(cases[i].seed);
      all.add(m, cases[i]);
      if (m.diverged) {
        div.push_back(seed);
        continue;
      }
      tilt.emplace_back(m.max_tilt_deg, seed);
      alt.emplace_back(m.altitude_loss, seed);
      eff += m.effort;
      kmax = std::max(kmax, m.max_kappa);
      if (m.has_swing) {
        peak.emplace_back(m.peak_swing_deg, seed);
        settle.emplace_back(std::isfinite(m.settling) ? m.settling : 1e9, seed);
      }
    }
    const int nf = all.cases - all.diverged, with_swing = all.with_swing;
    std::string dtext = fmt::format("{}/{}", div.size(), ms.size());
    if (!div.empty()) {
      dtext += " [";
      for (std::size_t i = 0; i < std::min<std::size_t>(div.size(), 6); ++i)
        dtext += (i ? " " : "") + std::to_string(div[i]);
      dtext += div.size() > 6 ? " ...]" : "]";
    }
    auto f = [](const std::pair<double, int>& q, const char* fmtx) {
      return q.second < 0 ? std::string("-") : fmt::format(fmt::runtime(fmtx), q.first, q.second);
    };
    auto sf = [](double s) { return s > 1e8 ? std::string("not settled") : fmt::format("{:.2f}", s); };
    const auto sw = quantile(settle, 1.0), s95 = quantile(settle, 0.95);
    o << fmt::format(
        "| {} | {} | {} | {:.1f} / {:.1f} | {} | {:.3f} | {} | {:.1f} | {}/{} ({:.1f} %) | {} | {} | {:.1f} | {:.3g} "
        "|\n",
        name, dtext, f(quantile(tilt, 1.0), "{:.1f} [{}]"), quantile(tilt, 0.95).first, quantile(tilt, 0.99).first,
        f(quantile(alt, 1.0), "{:.3f} [{}]"), quantile(alt, 0.95).first, f(quantile(peak, 1.0), "{:.1f} [{}]"),
        quantile(peak, 0.95).first, all.settled, with_swing, with_swing ? 100.0 * all.settled / with_swing : 0.0,
        s95.second < 0 ? "-" : sf(s95.first),
        sw.second < 0 ? std::string("-") : sf(sw.first) + fmt::format(" [{}]", sw.second), nf ? eff / nf : 0.0, kmax);
  }
  // Table 3.1 layout: mean RMS over the cases that did not diverge.
  o << "\nRMS over the run, mean over the cases that did not diverge (thesis Table 3.1 layout):\n\n";
  o << "| controller | x (m) | y (m) | z (m) | phi (deg) | theta (deg) | psi (deg) | alpha_x (deg) | alpha_y (deg) |\n";
  o << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, ms] : results) {
    std::array<double, 8> s{};
    int nf = 0, ns = 0;
    for (const auto& m : ms) {
      if (m.diverged) continue;
      ++nf;
      for (int i = 0; i < 3; ++i) s[static_cast<std::size_t>(i)] += m.rms_pos[static_cast<std::size_t>(i)];
      for (std::size_t i = 0; i < 3; ++i) s[3 + i] += m.rms_att_deg[i];
      if (m.has_swing) {
        ++ns;
        for (std::size_t i = 0; i < 2; ++i) s[6 + i] += m.rms_swing_deg[i];
      }
    }
    const double a = std::max(1, nf), b = std::max(1, ns);
    o << fmt::format("| {} | {:.3f} | {:.3f} | {:.3f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} |\n", name, s[0] / a,
                     s[1] / a, s[2] / a, s[3] / a, s[4] / a, s[5] / a, s[6] / b, s[7] / b);
  }
  // Per class.
  std::vector<std::string> kinds;
  kinds.reserve(per_kind.size());
  for (const auto& [k, n] : per_kind) kinds.push_back(k);
  o << "\nPer class: diverged / cases, settled within 3 s / cases with a payload at the end, mean cost:\n\n";
  tally_table(
      o, kinds, cases, results,
      [&kinds](const EnvelopeCase& c) {
        return static_cast<int>(std::find(kinds.begin(), kinds.end(), c.kind) - kinds.begin());
      },
      true);
  // Where in the ranges the misses are.
  const auto& rg = env.ranges;
  o << "\nBy cable length, by payload at the end and by control rate: diverged / cases, settled within 3 s / cases "
       "with a payload at the end:\n\n";
  const auto cable = range_bins(rg.cable_length, 4, "{:.3g}-{:.3g} m");
  tally_table(o, cable.labels, cases, results,
              [&](const EnvelopeCase& c) { return cable.bin(c.vehicle.cable_length); });
  o << "\n";
  auto payload = range_bins(rg.payload_mass, 3, "{:.3g}-{:.3g} kg");
  payload.labels.insert(payload.labels.begin(), "no payload");
  tally_table(o, payload.labels, cases, results,
              [&](const EnvelopeCase& c) { return c.payload_at_end ? 1 + payload.bin(c.vehicle.mass_payload) : 0; });
  o << "\n";
  std::vector<std::string> rates;
  rates.reserve(rg.rates_hz.size());
  for (double r : rg.rates_hz) rates.push_back(fmt::format("{:g} Hz", r));
  tally_table(o, rates, cases, results, [&rg](const EnvelopeCase& c) {
    const auto it = std::find(rg.rates_hz.begin(), rg.rates_hz.end(), c.rate_hz);
    return static_cast<int>(it - rg.rates_hz.begin());
  });
  swing_peak_tables(o, cases, results);
  wind_floor_table(o, cases, results);
  return o.str();
}

namespace {
/// A CSV field (RFC 4180): quoted, with its quotes doubled, when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}
}  // namespace

std::string envelope_csv(const std::vector<EnvelopeCase>& cases,
                         const std::vector<std::pair<std::string, std::vector<CaseMetrics>>>& results) {
  std::ostringstream o;
  o << "controller,seed,kind,rate_hz,payload_kg,payload_at_start,cable_m,vehicle_kg,rotor_tau_s,imu_lat_s,swing_lat_s,"
       "mocap_lat_s,cmd_lat_s,diverged,t_diverged,reason,max_tilt_deg,altitude_loss_m,peak_swing_deg,settling_s,"
       "rms_x,rms_y,rms_z,rms_phi,rms_theta,rms_psi,rms_ax,rms_ay,effort,max_kappa,cost,wind_floor_deg\n";
  for (const auto& [name, ms] : results)
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const auto& c = cases[i];
      const auto& m = ms[i];
      o << fmt::format(
          "{},{},{},{},{:.3f},{},{:.3f},{:.3f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{},{},{:.2f},{:.4f},{:.2f},{},"
          "{:.4f},{:.4f},{:.4f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.2f},{:.4g},{:.3f},{}\n",
          name, c.seed, c.kind, c.rate_hz, c.vehicle.mass_payload, c.scenario.payload_attached, c.vehicle.cable_length,
          c.vehicle.mass_vehicle, c.vehicle.rotor_time_constant, c.scenario.sensors.imu.latency,
          c.scenario.sensors.swing.latency, c.scenario.sensors.mocap.latency, c.scenario.command_latency, m.diverged,
          std::isfinite(m.t_diverged) ? fmt::format("{:.3f}", m.t_diverged) : "", csv_field(m.reason), m.max_tilt_deg,
          m.altitude_loss, m.peak_swing_deg, std::isfinite(m.settling) ? fmt::format("{:.3f}", m.settling) : "",
          m.rms_pos[0], m.rms_pos[1], m.rms_pos[2], m.rms_att_deg[0], m.rms_att_deg[1], m.rms_att_deg[2],
          m.rms_swing_deg[0], m.rms_swing_deg[1], m.effort, m.max_kappa, case_cost(m, c),
          std::isfinite(m.wind_floor_deg) ? fmt::format("{:.2f}", m.wind_floor_deg) : "");
    }
  return o.str();
}

}  // namespace antiswing::tools
