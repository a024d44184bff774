#include "antiswing/tools/closed_loop.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "antiswing/math/rotation.hpp"
#include "antiswing/mixer/mixer.hpp"
#include "antiswing/simulator/simulation.hpp"
#include "antiswing/tools/estimated_state_source.hpp"
#include "antiswing/tools/state_source.hpp"

namespace antiswing::tools {

double push_end(const sim::Scenario& scenario) {
  double end = std::numeric_limits<double>::quiet_NaN();
  for (const auto& e : scenario.events)
    if (e.kind == "push" && !(e.t + e.duration <= end)) end = e.t + e.duration;
  return end;
}

double tuning_cost(const Metrics& m, double T) {
  auto norm = [](const auto& a) {
    double s = 0.0;
    for (double v : a) s += v * v;
    return std::sqrt(s);
  };
  double c = norm(m.rms_pos) / 0.05 + norm(m.rms_att_deg) / 5.0 + norm(m.rms_swing_deg) / 5.0 +
             m.residual_swing_deg / 2.0;
  if (!std::isfinite(c)) c = 1e3;
  if (m.diverged) c += 100.0 + 100.0 * (1.0 - std::min(1.0, m.t_diverged / T));
  return c;
}

RunResult run_closed_loop(const sim::VehicleParams& vehicle, const sim::Scenario& scenario_in,
                          const std::string& controller_name, const control::ControllerConfig& cfg,
                          std::uint64_t seed, const RunOptions& opt) {
  sim::Scenario scenario = scenario_in;
  if (opt.duration > 0.0) scenario.duration = opt.duration;
  sim::Simulation simulation(vehicle, scenario, seed);
  auto controller = control::make_controller(controller_name, cfg);
  mixer::MixerParams mp;
  mp.geometry = vehicle.rotor_geometry();
  mp.omega_min = vehicle.omega_min;
  mp.omega_max = vehicle.omega_max;
  mixer::Mixer mix(mp);
  estimator::EstimatorParams est_params;
  est_params.cable_length = vehicle.cable_length;
  std::unique_ptr<StateSource> source_ptr;
  if (opt.state == StateKind::kEstimated) {
    source_ptr = std::make_unique<EstimatedStateSource>(est_params, scenario.sensors);
  } else {
    source_ptr = std::make_unique<DelayedTruthSource>();
  }
  StateSource& source = *source_ptr;

  const double rate = opt.controller_rate_hz > 0.0 ? opt.controller_rate_hz : cfg.rate_hz;
  const double dt_ctrl = 1.0 / rate;
  const double dt = simulation.dt();
  if (dt_ctrl < dt * 0.999) throw std::invalid_argument("controller rate above the simulation rate");
  const Setpoint sp = scenario.target();
  const Vector4d omega_hover = sim::hover_rotor_speeds(vehicle, scenario.payload_attached);
  Vector4d omega_cmd = omega_hover;
  control::SaturationFeedback sat;
  double next_ctrl = 0.0, next_trace = 0.0, u1 = 0.0;
  const double t_push = push_end(scenario);
  double t_push_start = std::numeric_limits<double>::quiet_NaN(), t_first_end = t_push_start;
  for (const auto& e : scenario.events)
    if (e.kind == "push" && !(e.t >= t_push_start)) {
      t_push_start = e.t;
      t_first_end = e.t + e.duration;
    }
  double s_res = 0.0;
  std::uint64_t n_res = 0;

  RunResult out;
  Metrics& m = out.metrics;
  std::array<double, 3> s_pos{}, s_att{};
  std::array<double, 2> s_sw{};
  double s_eff = 0.0, last_above = -1.0;
  std::uint64_t n = 0, n_ref = 0;
  Vector2d ref_sum = Vector2d::Zero(), swing_ref = Vector2d::Zero();

  while (!simulation.done()) {
    if (simulation.time() >= next_ctrl - 1e-9) {
      next_ctrl += dt_ctrl;
      if (const auto x = source.state()) {
        if (const auto w = controller->update(*x, sp, dt_ctrl, sat)) {
          const mixer::Allocation& a = mix.allocate(*w);
          omega_cmd = a.omega;
          u1 = w->u1;
          sat.thrust = a.saturation.thrust_changed;
          sat.roll_pitch = a.saturation.roll_pitch_reduced;
          sat.yaw = a.saturation.yaw_reduced;
          if (a.saturation.any()) ++m.saturated_steps;
        }
      }
    }
    simulation.step(omega_cmd);
    source.observe(simulation);
    const double t = simulation.time();
    const State8& x = simulation.truth();
    // Divergence: non-finite, tilt or swing beyond 90 deg, ground contact.
    const double lim = 90.0 * math::kDegToRad;
    std::string why;
    if (!x.q.allFinite() || !x.qd.allFinite()) why = "non-finite state";
    else if (std::abs(x.q(idx::kPhi)) > lim || std::abs(x.q(idx::kTheta)) > lim) why = "tilt > 90 deg";
    else if (std::abs(x.q(idx::kAlphaX)) > lim || std::abs(x.q(idx::kAlphaY)) > lim) why = "swing > 90 deg";
    else if (x.q(idx::kZ) < 0.0) why = "ground (z < 0)";
    if (!why.empty()) {
      m.diverged = true;
      m.t_diverged = t;
      m.divergence_reason = why;
      break;
    }
    const Vector3d e_p = x.q.head<3>() - sp.p_WB;
    const Vector3d att(x.q(idx::kPhi), x.q(idx::kTheta), math::wrap_pi(x.q(idx::kPsi) - sp.psi));
    const Vector2d sw = x.q.tail<2>();
    for (int i = 0; i < 3; ++i) {
      s_pos[static_cast<std::size_t>(i)] += e_p(i) * e_p(i);
      s_att[static_cast<std::size_t>(i)] += att(i) * att(i);
    }
    for (int i = 0; i < 2; ++i) s_sw[static_cast<std::size_t>(i)] += sw(i) * sw(i);
    s_eff += (simulation.plant().rotor_speeds() - omega_hover).squaredNorm() / 4.0;
    ++n;
    // Swing reference: its mean over the 1 s before the push (the equilibrium in the wind).
    if (t < t_push_start && t >= t_push_start - 1.0) {
      ref_sum += sw;
      swing_ref = ref_sum / static_cast<double>(++n_ref);
    }
    const double sw_deg = sw.norm() * math::kRadToDeg;
    if (t >= t_push_start) m.peak_swing_deg = std::max(m.peak_swing_deg, sw_deg);
    const double dev_deg = (sw - swing_ref).norm() * math::kRadToDeg;
    if (dev_deg > kSettleDeg) last_above = t;
    if (t >= t_first_end) {
      s_res += dev_deg * dev_deg;
      ++n_res;
    }
    if (opt.record_trace && t >= next_trace - 1e-9) {
      next_trace += 1.0 / opt.trace_rate_hz;
      TraceRow r;
      r.t = t;
      r.e_p = e_p;
      r.att_deg = att * math::kRadToDeg;
      r.swing_deg = sw * math::kRadToDeg;
      r.u1 = u1;
      const auto st = controller->status();
      r.gamma = st.gamma;
      r.kappa0 = st.kappa_hat[0];
      r.rho = st.rho;
      out.trace.push_back(r);
    }
  }
  m.duration = simulation.time();
  const double N = std::max<double>(1.0, static_cast<double>(n));
  for (std::size_t i = 0; i < 3; ++i) {
    m.rms_pos[i] = std::sqrt(s_pos[i] / N);
    m.rms_att_deg[i] = std::sqrt(s_att[i] / N) * math::kRadToDeg;
  }
  for (std::size_t i = 0; i < 2; ++i) m.rms_swing_deg[i] = std::sqrt(s_sw[i] / N) * math::kRadToDeg;
  m.effort = std::sqrt(s_eff / N);
  m.residual_swing_deg = n_res ? std::sqrt(s_res / static_cast<double>(n_res)) : 0.0;
  m.rejected_states = controller->status().rejected_inputs;
  // Settled: below 2 deg from some time after the push on, and for at least the last 1 s.
  if (!m.diverged && std::isfinite(t_push) && last_above < m.duration - 1.0) {
    m.settled = true;
    m.settling_time = std::max(0.0, last_above - t_push);
  }
  return out;
}

}  // namespace antiswing::tools
