#include "antiswing/tools/closed_loop.hpp"

#include <stdexcept>

#include "antiswing/math/rotation.hpp"
#include "antiswing/tools/estimated_state_source.hpp"

namespace antiswing::tools {
namespace {

mixer::MixerParams mixer_params(const sim::VehicleParams& vehicle) {
  mixer::MixerParams mp;
  mp.geometry = vehicle.rotor_geometry();
  mp.omega_min = vehicle.omega_min;
  mp.omega_max = vehicle.omega_max;
  return mp;
}

std::unique_ptr<StateSource> make_source(StateKind kind, const sim::VehicleParams& vehicle,
                                         const sim::Scenario& scenario) {
  if (kind == StateKind::kTruth) return std::make_unique<DelayedTruthSource>();
  estimator::EstimatorParams p;
  p.cable_length = vehicle.cable_length;
  return std::make_unique<EstimatedStateSource>(p, scenario.sensors);
}

}  // namespace

ClosedLoop::ClosedLoop(const sim::VehicleParams& vehicle, const sim::Scenario& scenario,
                       const std::string& controller_name, const control::ControllerConfig& cfg, std::uint64_t seed,
                       double rate_hz, StateKind state)
    : simulation_(vehicle, scenario, seed),
      controller_(control::make_controller(controller_name, cfg)),
      mixer_(mixer_params(vehicle)),
      source_(make_source(state, vehicle, scenario)),
      dt_ctrl_(1.0 / rate_hz),
      sp_(scenario.target()),
      omega_hover_(sim::hover_rotor_speeds(vehicle, scenario.payload_attached)),
      omega_cmd_(omega_hover_) {
  if (dt_ctrl_ < simulation_.dt() * 0.999) throw std::invalid_argument("controller rate above the simulation rate");
}

void ClosedLoop::step() {
  if (simulation_.time() >= next_ctrl_ - 1e-9) {
    next_ctrl_ += dt_ctrl_;
    if (const auto x = source_->state()) {
      if (const auto w = controller_->update(*x, sp_, dt_ctrl_, sat_)) {
        const mixer::Allocation& a = mixer_.allocate(*w);
        omega_cmd_ = a.omega;
        u1_ = w->u1;
        sat_.thrust = a.saturation.thrust_changed;
        sat_.roll_pitch = a.saturation.roll_pitch_reduced;
        sat_.yaw = a.saturation.yaw_reduced;
        if (a.saturation.any()) ++saturated_steps_;
      }
    }
  }
  simulation_.step(omega_cmd_);
  source_->observe(simulation_);
}

RunResult run_closed_loop(const sim::VehicleParams& vehicle, const sim::Scenario& scenario_in,
                          const std::string& controller_name, const control::ControllerConfig& cfg, std::uint64_t seed,
                          const RunOptions& opt) {
  sim::Scenario scenario = scenario_in;
  if (opt.duration > 0.0) scenario.duration = opt.duration;
  const double rate = opt.controller_rate_hz > 0.0 ? opt.controller_rate_hz : cfg.rate_hz;
  ClosedLoop loop(vehicle, scenario, controller_name, cfg, seed, rate, opt.state);
  MetricsAccumulator acc(scenario, loop.hover_rotor_speeds());
  RunResult out;
  double next_trace = 0.0;
  while (!loop.done()) {
    loop.step();
    const double t = loop.time();
    const State8& x = loop.truth();
    if (std::string why = divergence_reason(x); !why.empty()) {
      acc.diverge(t, why);
      break;
    }
    const Errors e = errors(x, loop.setpoint());
    acc.add(t, e, loop.rotor_speeds());
    if (opt.record_trace && t >= next_trace - 1e-9) {
      next_trace += 1.0 / opt.trace_rate_hz;
      TraceRow r;
      r.t = t;
      r.e_p = e.e_p;
      r.att_deg = e.att * math::kRadToDeg;
      r.swing_deg = e.swing * math::kRadToDeg;
      r.u1 = loop.u1();
      const auto st = loop.controller_status();
      r.gamma = st.gamma;
      r.kappa0 = st.kappa_hat[0];
      r.rho = st.rho;
      out.trace.push_back(r);
    }
  }
  out.metrics = acc.finish(loop.time(), loop.controller_status().rejected_inputs, loop.saturated_steps());
  return out;
}

}  // namespace antiswing::tools
