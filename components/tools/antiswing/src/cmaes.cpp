#include "antiswing/tools/cmaes.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace antiswing::tools {

CmaesResult cmaes_minimize(const std::function<double(const std::vector<double>&)>& f, const std::vector<double>& x0,
                           const CmaesOptions& opt, const std::function<void(int, double, double)>& progress) {
  const auto n = static_cast<int>(x0.size());
  const double nd = n;
  std::mt19937_64 rng(opt.rng_seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  CmaesResult res;
  res.best_f = std::numeric_limits<double>::infinity();
  res.best_x = x0;

  auto evaluate = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd c = x.cwiseMax(0.0).cwiseMin(1.0);
    const double out = (x - c).squaredNorm();
    std::vector<double> v(c.data(), c.data() + n);
    double y = f(v);
    if (!std::isfinite(y)) y = std::numeric_limits<double>::max() / 4;
    ++res.evaluations;
    if (y < res.best_f) {
      res.best_f = y;
      res.best_x = v;
    }
    return y + opt.penalty * out;
  };

  int lambda = opt.lambda0 > 0 ? opt.lambda0 : 4 + static_cast<int>(std::floor(3.0 * std::log(nd)));
  Eigen::VectorXd start = Eigen::Map<const Eigen::VectorXd>(x0.data(), n);
  for (int restart = 0; restart <= opt.max_restarts && res.evaluations < opt.budget; ++restart) {
    res.restarts = restart;
    // Strategy parameters (tutorial, Table 1).
    const int mu = lambda / 2;
    Eigen::VectorXd w(mu);
    for (int i = 0; i < mu; ++i) w(i) = std::log((lambda + 1) / 2.0) - std::log(i + 1.0);
    w /= w.sum();
    const double mueff = 1.0 / w.squaredNorm();
    const double cs = (mueff + 2.0) / (nd + mueff + 5.0);
    const double ds = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff - 1.0) / (nd + 1.0)) - 1.0) + cs;
    const double cc = (4.0 + mueff / nd) / (nd + 4.0 + 2.0 * mueff / nd);
    const double c1 = 2.0 / ((nd + 1.3) * (nd + 1.3) + mueff);
    const double cmu = std::min(1.0 - c1, 2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nd + 2.0) * (nd + 2.0) + mueff));
    const double chi_n = std::sqrt(nd) * (1.0 - 1.0 / (4.0 * nd) + 1.0 / (21.0 * nd * nd));

    Eigen::VectorXd m = start, pc = Eigen::VectorXd::Zero(n), ps = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd C = Eigen::MatrixXd::Identity(n, n), B = C;
    Eigen::VectorXd D = Eigen::VectorXd::Ones(n);
    double sigma = opt.sigma0;
    double gen_best = std::numeric_limits<double>::infinity();
    int since_improve = 0;
    const int stall = opt.stall_generations > 0 ? opt.stall_generations : 10 + static_cast<int>(30.0 * nd / lambda);
    for (int g = 0; res.evaluations < opt.budget; ++g) {
      ++res.generations;
      std::vector<Eigen::VectorXd> xs(static_cast<std::size_t>(lambda)), ys(static_cast<std::size_t>(lambda));
      std::vector<double> fs(static_cast<std::size_t>(lambda));
      int count = 0;
      for (int k = 0; k < lambda && res.evaluations < opt.budget; ++k, ++count) {
        Eigen::VectorXd z(n);
        for (int i = 0; i < n; ++i) z(i) = normal(rng);
        const auto ks = static_cast<std::size_t>(k);
        ys[ks] = B * D.cwiseProduct(z);
        xs[ks] = m + sigma * ys[ks];
        fs[ks] = evaluate(xs[ks]);
      }
      if (count < lambda) break;  // budget spent mid-generation
      std::vector<int> order(static_cast<std::size_t>(lambda));
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(),
                [&](int a, int b) { return fs[static_cast<std::size_t>(a)] < fs[static_cast<std::size_t>(b)]; });
      Eigen::VectorXd yw = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < mu; ++i) yw += w(i) * ys[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
      m += sigma * yw;
      // C^-1/2 yw = B D^-1 B^T yw
      const Eigen::VectorXd cinv_yw = B * (B.transpose() * yw).cwiseQuotient(D);
      ps = (1.0 - cs) * ps + std::sqrt(cs * (2.0 - cs) * mueff) * cinv_yw;
      const double hsig_lhs = ps.norm() / std::sqrt(1.0 - std::pow(1.0 - cs, 2.0 * (g + 1)));
      const bool hsig = hsig_lhs < (1.4 + 2.0 / (nd + 1.0)) * chi_n;
      pc = (1.0 - cc) * pc + (hsig ? std::sqrt(cc * (2.0 - cc) * mueff) : 0.0) * yw;
      Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < mu; ++i) {
        const auto& y = ys[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
        rank_mu += w(i) * y * y.transpose();
      }
      const double dh = hsig ? 0.0 : cc * (2.0 - cc);
      C = (1.0 - c1 - cmu + c1 * dh) * C + c1 * pc * pc.transpose() + cmu * rank_mu;
      sigma *= std::exp(cs / ds * (ps.norm() / chi_n - 1.0));
      sigma = std::min(sigma, 1.0);
      C = 0.5 * (C + C.transpose());
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);
      B = es.eigenvectors();
      D = es.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
      const double fbest = fs[static_cast<std::size_t>(order[0])];
      // (The first generation always counts as an improvement: with gen_best = inf the
      // relative margin below would be inf - inf = NaN and no generation would ever count.)
      if (!std::isfinite(gen_best) || fbest < gen_best - 1e-12 * std::abs(gen_best)) {
        gen_best = fbest;
        since_improve = 0;
      } else {
        ++since_improve;
      }
      if (progress) progress(res.evaluations, res.best_f, sigma);
      if (sigma * D.maxCoeff() < opt.tol_sigma || since_improve > stall) break;
    }
    lambda *= 2;
    // Restart from the best point so far (the tuning budget is small; IPOP-local variant).
    start = Eigen::Map<const Eigen::VectorXd>(res.best_x.data(), n);
  }
  return res;
}

}  // namespace antiswing::tools
