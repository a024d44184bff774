#pragma once
/// The automated gain search used for every tuned controller setting (anti_swing,
/// adaptive_baseline, pid; never anti_swing_thesis): a seeded (1+1) evolution strategy
/// with the 1/5th success rule, on normalised coordinates (log of the gain for positive
/// gains, linear for signed ones), each knob bounded to [lo, hi]. One evaluation = the
/// mean tuning_cost (cost.hpp) over the tuning seeds on the tuning scenario, and,
/// if `also_rates_hz` is set, over the controller rates {run rate} + also_rates_hz
/// (every seed at every rate, equally weighted: gains robust to a slower loop).
/// Fixed budget of evaluations, the same for every controller.
#include <functional>
#include <string>
#include <vector>

#include "antiswing/tools/cmaes.hpp"
#include "antiswing/tools/cost.hpp"
#include "antiswing/tools/graph_flight.hpp"

namespace antiswing::tools {

/// One tuned quantity (possibly several config entries kept equal, e.g. the x and y rows).
struct Knob {
  std::string name;
  double lo = 0.0, hi = 0.0;  ///< bounds; 0, 0: a factor `span` around the start (log knobs)
  bool log = true;
  std::function<double(const control::ControllerConfig&)> get;
  std::function<void(control::ControllerConfig&, double)> set;
};

/// The knobs of a controller type; the bounds are a factor `span` around the values of
/// `init` for log knobs. An anti_swing start with a swing schedule has no knobs for the gains
/// its table replaces (upsilon_u, gamma_u; lambda.xy, gamma_a.xy when the table has those
/// columns); the table itself is carried to the output unchanged.
/// @throws std::invalid_argument for an unknown type.
std::vector<Knob> knobs_for(const control::ControllerConfig& init, double span = 30.0);

struct TuneOptions {
  int budget = 200;                                   ///< cost evaluations (the initial point included)
  std::vector<std::uint64_t> seeds = tuning_seeds();  ///< tuning seeds (cost.hpp; never the eval seeds)
  std::uint64_t rng_seed = 1;                         ///< the search's own randomness
  double sigma0 = 0.15;                               ///< initial step, normalised units
  RunOptions run;                                     ///< run.controller_rate_hz: the first rate (0: the config's)
  /// Further controller rates, Hz, at which every candidate is also run (each seed at
  /// each rate); empty: the one rate of `run` only.
  std::vector<double> also_rates_hz;
};

struct TuneResult {
  control::ControllerConfig best;
  double initial_cost = 0.0;
  double best_cost = 0.0;
  int evaluations = 0;
  int accepted = 0;
};

/// Mean tuning cost of `cfg` over the seeds and the rates (run rate + also_rates_hz).
double evaluate_cost(const sim::VehicleParams& v, const sim::Scenario& s, const std::string& name,
                     const control::ControllerConfig& cfg, const TuneOptions& opt);

/// The same knobs (knobs_for) searched by CMA-ES with IPOP restarts (cmaes.hpp) on the
/// normalised box, minimising `cost` (e.g. the mean envelope case cost over a fixed sample of
/// the tuning envelope). copt.budget counts the initial point. TuneResult::accepted is the
/// number of CMA-ES generations; `restarts` (if set) receives the number of restarts.
TuneResult tune_cmaes(const std::string& name, const control::ControllerConfig& init,
                      const std::function<double(const control::ControllerConfig&)>& cost, const CmaesOptions& copt,
                      const std::function<void(int, double, double)>& progress = {}, int* restarts = nullptr);

TuneResult tune(const sim::VehicleParams& v, const sim::Scenario& s, const std::string& name,
                const control::ControllerConfig& init, const TuneOptions& opt,
                const std::function<void(int, double, double)>& progress = {});

}  // namespace antiswing::tools
