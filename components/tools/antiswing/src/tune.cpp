#include "antiswing/tools/tune.hpp"

#include "antiswing/tools/cmaes.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace antiswing::tools {
namespace {

using control::ControllerConfig;

/// A log knob over entries `idx` of an array member reached by `arr`.
template <class Arr>
Knob group(const std::string& name, Arr arr, const std::vector<std::size_t>& idx) {
  Knob k;
  k.name = name;
  k.get = [arr, idx](const ControllerConfig& c) { return (*arr(const_cast<ControllerConfig&>(c)))[idx[0]]; };
  k.set = [arr, idx](ControllerConfig& c, double v) {
    for (std::size_t i : idx) (*arr(c))[i] = v;
  };
  return k;
}

template <class Member>
Knob scalar(const std::string& name, Member m, bool log, double lo = 0, double hi = 0) {
  Knob k;
  k.name = name;
  k.log = log;
  k.lo = lo;
  k.hi = hi;
  k.get = [m](const ControllerConfig& c) { return *m(const_cast<ControllerConfig&>(c)); };
  k.set = [m](ControllerConfig& c, double v) { *m(c) = v; };
  return k;
}

/// m/rad: the search range of Gamma_u with attitude_loop = inner_pd, [-span, span]. On
/// hover_push_wind with the inner PD of the tuned setting the swing loop is unstable near
/// -0.08 (negative swing stiffness beyond gravity's, Upsilon_u = 0.01) and damps less and
/// less above +0.01 (docs/controller.md, (2.6')).
constexpr double kInnerGammaUSpan = 0.1;

}  // namespace

std::vector<Knob> knobs_for(const ControllerConfig& init, double span) {
  std::vector<Knob> k;
  if (init.type == control::ControllerType::kAntiSwing) {
    auto ya = [](ControllerConfig& c) { return &c.anti_swing.upsilon_a; };
    auto ga = [](ControllerConfig& c) { return &c.anti_swing.gamma_a; };
    auto la = [](ControllerConfig& c) { return &c.anti_swing.lambda; };
    auto yu = [](ControllerConfig& c) { return &c.anti_swing.upsilon_u; };
    auto gu = [](ControllerConfig& c) { return &c.anti_swing.gamma_u; };
    // attitude_loop = inner_pd: the attitude rows of the law are not used; the inner PD's are the knobs.
    const bool inner = init.anti_swing.attitude_loop == control::AttitudeLoop::kInnerPd;
    // A swing schedule (2.6''') reads Upsilon_u, Gamma_u (and, with those columns, the x, y entries of
    // Lambda and Gamma_a) from its table: the fixed values are not read, so they are no knobs.
    const auto& sched = init.anti_swing.swing_schedule;
    const bool scheduled = !sched.cable.empty();
    k.push_back(group("upsilon_a.xy", ya, {0, 1}));
    k.push_back(group("upsilon_a.z", ya, {2}));
    if (!inner) k.push_back(group("upsilon_a.roll_pitch", ya, {3, 4}));
    if (!(scheduled && !sched.gamma_a.empty())) k.push_back(group("gamma_a.xy", ga, {0, 1}));
    k.push_back(group("gamma_a.z", ga, {2}));
    if (!inner) {
      k.push_back(group("gamma_a.roll_pitch", ga, {3, 4}));
      k.push_back(group("gamma_a.yaw", ga, {5}));
    }
    if (!(scheduled && !sched.lambda.empty())) k.push_back(group("lambda.xy", la, {0, 1}));
    k.push_back(group("lambda.z", la, {2}));
    if (!inner) {
      k.push_back(group("lambda.roll_pitch", la, {3, 4}));
      k.push_back(group("lambda.yaw", la, {5}));
    } else {
      auto akp = [](ControllerConfig& c) { return &c.anti_swing.attitude.kp; };
      auto akd = [](ControllerConfig& c) { return &c.anti_swing.attitude.kd; };
      k.push_back(group("attitude.kp.roll_pitch", akp, {0, 1}));
      k.push_back(group("attitude.kd.roll_pitch", akd, {0, 1}));
    }
    if (!scheduled) {
      k.push_back(group("upsilon_u", yu, {0, 1}));
      k.push_back(group("gamma_u", gu, {0, 1}));
      if (inner) {  // (2.6'): Gamma_u of either sign, a negative one is phase lead for the inner loop's lag
        k.back().log = false;
        k.back().lo = -kInnerGammaUSpan;
        k.back().hi = kInnerGammaUSpan;
      }
    }
    auto k0 = [](ControllerConfig& c) { return &c.anti_swing.kappa_hat0; };
    k.push_back(group("kappa_hat0", k0, {0, 1, 2}));
    k.push_back(scalar(
        "beta", [](ControllerConfig& c) { return &c.anti_swing.beta; }, true, 1.5, 1000.0));
    k.push_back(scalar(
        "eps", [](ControllerConfig& c) { return &c.anti_swing.eps; }, true, 1e-3, 100.0));
    if (init.anti_swing.sigma > 0.0)
      k.push_back(scalar(
          "sigma", [](ControllerConfig& c) { return &c.anti_swing.sigma; }, true, 0.01, 20.0));
    if (init.anti_swing.rho_max > 0.0)
      k.push_back(scalar(
          "rho_max", [](ControllerConfig& c) { return &c.anti_swing.rho_max; }, true, 1e-3, 20.0));
    if (init.anti_swing.mass_adapt_gain > 0.0)
      k.push_back(scalar(
          "mass_adapt_gain", [](ControllerConfig& c) { return &c.anti_swing.mass_adapt_gain; }, true, 1e-3, 2.0));
  } else if (init.type == control::ControllerType::kAdaptiveBaseline) {
    auto kp = [](ControllerConfig& c) { return &c.adaptive_baseline.kp; };
    auto kd = [](ControllerConfig& c) { return &c.adaptive_baseline.kd; };
    auto akp = [](ControllerConfig& c) { return &c.adaptive_baseline.attitude.kp; };
    auto akd = [](ControllerConfig& c) { return &c.adaptive_baseline.attitude.kd; };
    k.push_back(group("kp.xy", kp, {0, 1}));
    k.push_back(group("kp.z", kp, {2}));
    k.push_back(group("kd.xy", kd, {0, 1}));
    k.push_back(group("kd.z", kd, {2}));
    k.push_back(scalar(
        "lambda_s", [](ControllerConfig& c) { return &c.adaptive_baseline.lambda_s; }, false, -1.5, 1.5));
    k.push_back(scalar(
        "k_theta", [](ControllerConfig& c) { return &c.adaptive_baseline.k_theta; }, true));
    k.push_back(group("attitude.kp.roll_pitch", akp, {0, 1}));
    k.push_back(group("attitude.kd.roll_pitch", akd, {0, 1}));
  } else if (init.type == control::ControllerType::kPid) {
    auto pp = [](ControllerConfig& c) { return &c.pid.pos_p; };
    auto vp = [](ControllerConfig& c) { return &c.pid.vel_p; };
    auto vi = [](ControllerConfig& c) { return &c.pid.vel_i; };
    auto ap = [](ControllerConfig& c) { return &c.pid.att_p; };
    auto rp = [](ControllerConfig& c) { return &c.pid.rate_p; };
    k.push_back(group("pos_p.xy", pp, {0, 1}));
    k.push_back(group("pos_p.z", pp, {2}));
    k.push_back(group("vel_p.xy", vp, {0, 1}));
    k.push_back(group("vel_p.z", vp, {2}));
    k.push_back(group("vel_i.xy", vi, {0, 1}));
    k.push_back(group("vel_i.z", vi, {2}));
    k.push_back(group("att_p.roll_pitch", ap, {0, 1}));
    k.push_back(group("rate_p.roll_pitch", rp, {0, 1}));
  } else if (init.type == control::ControllerType::kLqr) {
    using M = double control::LqrParams::*;
    const std::vector<std::pair<std::string, M>> weights{
        {"q_pos_xy", &control::LqrParams::q_pos_xy},   {"q_pos_z", &control::LqrParams::q_pos_z},
        {"q_att_rp", &control::LqrParams::q_att_rp},   {"q_swing", &control::LqrParams::q_swing},
        {"q_vel_xy", &control::LqrParams::q_vel_xy},   {"q_vel_z", &control::LqrParams::q_vel_z},
        {"q_rate_rp", &control::LqrParams::q_rate_rp}, {"q_swing_rate", &control::LqrParams::q_swing_rate},
        {"q_int_xy", &control::LqrParams::q_int_xy},   {"q_int_z", &control::LqrParams::q_int_z},
        {"r_thrust", &control::LqrParams::r_thrust},   {"r_torque_rp", &control::LqrParams::r_torque_rp}};
    for (const auto& [n, member] : weights) {
      const M mp = member;  // a structured binding cannot be captured before C++20 in clang 14
      Knob kn;
      kn.name = n;
      kn.get = [mp](const ControllerConfig& c) { return c.lqr.*mp; };
      kn.set = [mp](ControllerConfig& c, double v) { c.lqr.*mp = v; };
      k.push_back(kn);
    }
  } else {
    throw std::invalid_argument("no tuning knobs for controller type '" + control::to_string(init.type) + "'");
  }
  for (Knob& kn : k) {
    if (!kn.log || kn.hi > kn.lo) continue;  // explicit bounds kept
    const double v = kn.get(init);
    if (!(v > 0.0)) throw std::invalid_argument("tuning: knob " + kn.name + " must start > 0");
    kn.lo = v / span;
    kn.hi = v * span;
  }
  return k;
}

double evaluate_cost(const sim::VehicleParams& v, const sim::Scenario& s, const std::string& name,
                     const ControllerConfig& cfg, const TuneOptions& opt) {
  RunOptions ro = opt.run;
  ro.record_trace = false;
  std::vector<double> rates{opt.run.controller_rate_hz};
  rates.insert(rates.end(), opt.also_rates_hz.begin(), opt.also_rates_hz.end());
  double sum = 0.0;
  for (double rate : rates) {
    ro.controller_rate_hz = rate;
    for (std::uint64_t seed : opt.seeds) {
      try {
        sum += tuning_cost(run_closed_loop(v, s, name, cfg, seed, ro).metrics, s.duration);
      } catch (const std::invalid_argument&) {
        sum += TuningCost::kRefusedCost;  // gains the controller refuses
      }
    }
  }
  return sum / static_cast<double>(std::max<std::size_t>(1, opt.seeds.size() * rates.size()));
}

TuneResult tune(const sim::VehicleParams& v, const sim::Scenario& s, const std::string& name,
                const ControllerConfig& init, const TuneOptions& opt,
                const std::function<void(int, double, double)>& progress) {
  const std::vector<Knob> knobs = knobs_for(init);
  const std::size_t n = knobs.size();
  auto to_unit = [&](const ControllerConfig& c) {
    std::vector<double> u(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Knob& k = knobs[i];
      const double x = std::clamp(k.get(c), k.lo, k.hi);
      u[i] = k.log ? std::log(x / k.lo) / std::log(k.hi / k.lo) : (x - k.lo) / (k.hi - k.lo);
    }
    return u;
  };
  auto from_unit = [&](const std::vector<double>& u) {
    ControllerConfig c = init;
    for (std::size_t i = 0; i < n; ++i) {
      const Knob& k = knobs[i];
      const double x = k.log ? k.lo * std::pow(k.hi / k.lo, u[i]) : k.lo + u[i] * (k.hi - k.lo);
      k.set(c, x);
    }
    return c;
  };
  std::mt19937_64 rng(opt.rng_seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  TuneResult res;
  std::vector<double> x = to_unit(init);
  res.best = init;
  res.initial_cost = res.best_cost = evaluate_cost(v, s, name, init, opt);
  res.evaluations = 1;
  if (progress) progress(res.evaluations, res.best_cost, opt.sigma0);
  double sigma = opt.sigma0;
  while (res.evaluations < opt.budget) {
    std::vector<double> y = x;
    for (double& yi : y) yi = std::clamp(yi + sigma * normal(rng), 0.0, 1.0);
    const ControllerConfig cand = from_unit(y);
    const double c = evaluate_cost(v, s, name, cand, opt);
    ++res.evaluations;
    if (c < res.best_cost) {
      res.best_cost = c;
      res.best = cand;
      x = y;
      ++res.accepted;
      sigma = std::min(0.5, sigma * 1.5);
    } else {
      sigma = std::max(1e-3, sigma * std::pow(1.5, -0.25));  // 1/5th success rule
    }
    if (progress) progress(res.evaluations, res.best_cost, sigma);
  }
  return res;
}

TuneResult tune_cmaes(const std::string& name, const ControllerConfig& init,
                      const std::function<double(const ControllerConfig&)>& cost, const CmaesOptions& copt,
                      const std::function<void(int, double, double)>& progress, int* restarts) {
  (void)name;
  const std::vector<Knob> knobs = knobs_for(init);
  const std::size_t n = knobs.size();
  auto from_unit = [&](const std::vector<double>& u) {
    ControllerConfig c = init;
    for (std::size_t i = 0; i < n; ++i) {
      const Knob& k = knobs[i];
      const double x = k.log ? k.lo * std::pow(k.hi / k.lo, u[i]) : k.lo + u[i] * (k.hi - k.lo);
      k.set(c, x);
    }
    return c;
  };
  std::vector<double> x0(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Knob& k = knobs[i];
    const double x = std::clamp(k.get(init), k.lo, k.hi);
    x0[i] = k.log ? std::log(x / k.lo) / std::log(k.hi / k.lo) : (x - k.lo) / (k.hi - k.lo);
  }
  TuneResult res;
  res.best = init;
  res.initial_cost = cost(init);
  auto f = [&](const std::vector<double>& u) {
    try {
      return cost(from_unit(u));
    } catch (const std::invalid_argument&) {
      return TuningCost::kRefusedCost;
    }
  };
  CmaesOptions o = copt;
  o.budget = std::max(0, copt.budget - 1);  // the initial point is one evaluation of the budget
  const CmaesResult r = cmaes_minimize(f, x0, o, progress);
  res.evaluations = r.evaluations + 1;
  res.accepted = r.generations;
  if (restarts) *restarts = r.restarts;
  if (r.best_f < res.initial_cost) {
    res.best = from_unit(r.best_x);
    res.best_cost = r.best_f;
  } else {
    res.best_cost = res.initial_cost;
  }
  return res;
}

}  // namespace antiswing::tools
