#pragma once
/// CMA-ES (covariance matrix adaptation evolution strategy, (mu/mu_w, lambda) with rank-one
/// and rank-mu updates and cumulative step-size adaptation, after N. Hansen, "The CMA
/// Evolution Strategy: A Tutorial", 2016, eqs. (30)-(47)), with IPOP restarts (population
/// doubled at each restart: Auger & Hansen 2005). Minimises f over the box [0, 1]^n:
/// a candidate outside is evaluated at its projection onto the box plus a quadratic
/// penalty on the distance (so the distribution is pushed back inside). Seeded, no clock.
#include <cstdint>
#include <functional>
#include <vector>

namespace antiswing::tools {

struct CmaesOptions {
  int budget = 200;            ///< function evaluations in total (restarts included)
  double sigma0 = 0.2;         ///< initial step size, box units
  int lambda0 = 0;             ///< first population size; 0: 4 + floor(3 ln n)
  std::uint64_t rng_seed = 1;  ///< the search's randomness
  int max_restarts = 9;        ///< IPOP restarts at most
  double tol_sigma = 1e-4;     ///< restart when sigma * sqrt(max eig C) falls below this
  int stall_generations = 0;   ///< restart after this many generations without improvement (0: 10 + 30 n / lambda)
  double penalty = 1e3;        ///< weight of the squared distance outside the box
};

struct CmaesResult {
  std::vector<double> best_x;  ///< in the box
  double best_f = 0.0;
  int evaluations = 0;
  int restarts = 0;
  int generations = 0;
};

/// Minimises f from x0 (in the box). `progress(evaluations, best_f, sigma)` after each
/// generation, if set.
CmaesResult cmaes_minimize(const std::function<double(const std::vector<double>&)>& f, const std::vector<double>& x0,
                           const CmaesOptions& opt, const std::function<void(int, double, double)>& progress = {});

}  // namespace antiswing::tools
