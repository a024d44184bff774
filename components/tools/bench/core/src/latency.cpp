#include "antiswing/bench/latency.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace antiswing::bench {
namespace {

double nearest_rank(const std::vector<double>& sorted, double p) {
  const auto n = static_cast<double>(sorted.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(p * n)));
  return sorted[std::min(rank, sorted.size()) - 1];
}

/// sample stamp -> publish stamp of the first message published with it.
std::unordered_map<std::uint64_t, std::uint64_t> first_by_sample(const std::vector<Stamp>& v) {
  std::unordered_map<std::uint64_t, std::uint64_t> m;
  for (const auto& s : v) {
    auto [it, fresh] = m.try_emplace(s.sample_ns, s.publish_ns);
    if (!fresh && s.publish_ns < it->second) it->second = s.publish_ns;
  }
  return m;
}

double diff(std::uint64_t later, std::uint64_t earlier) {
  return static_cast<double>(later) - static_cast<double>(earlier);
}

}  // namespace

LatencyStats latency_stats(std::vector<double> d) {
  LatencyStats out;
  if (d.empty()) return out;
  std::sort(d.begin(), d.end());
  constexpr double kUs = 1e-3;
  out.count = d.size();
  out.mean_us = std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size()) * kUs;
  out.min_us = d.front() * kUs;
  out.median_us = nearest_rank(d, 0.5) * kUs;
  out.p99_us = nearest_rank(d, 0.99) * kUs;
  out.p999_us = nearest_rank(d, 0.999) * kUs;
  out.max_us = d.back() * kUs;
  return out;
}

ChainLatency chain_latency(const ChainStamps& s) {
  const auto imu = first_by_sample(s.imu);
  const auto wrench = first_by_sample(s.wrench);
  const auto motors = first_by_sample(s.motors);
  const auto state = first_by_sample(s.state);

  std::vector<double> imu_pub, imu_state, state_wrench, wrench_motors, pub_motors, total;
  for (const auto& [sample, state_pub] : state) {
    const auto i = imu.find(sample);
    const auto w = wrench.find(sample);
    const auto m = motors.find(sample);
    if (i == imu.end() || w == wrench.end() || m == motors.end()) continue;
    imu_pub.push_back(diff(i->second, sample));
    imu_state.push_back(diff(state_pub, i->second));
    state_wrench.push_back(diff(w->second, state_pub));
    wrench_motors.push_back(diff(m->second, w->second));
    pub_motors.push_back(diff(m->second, i->second));
    total.push_back(diff(m->second, sample));
  }
  ChainLatency out;
  out.imu_chains = total.size();
  out.imu_publish = latency_stats(std::move(imu_pub));
  out.imu_to_state = latency_stats(std::move(imu_state));
  out.state_to_wrench = latency_stats(std::move(state_wrench));
  out.wrench_to_motors = latency_stats(std::move(wrench_motors));
  out.imu_pub_to_motors = latency_stats(std::move(pub_motors));
  out.imu_to_motors = latency_stats(std::move(total));

  // States by publish time (first publication of each stamp), for "first state after the pose".
  std::vector<Stamp> states;
  states.reserve(state.size());
  for (const auto& [sample, pub] : state) states.push_back({sample, pub});
  std::sort(states.begin(), states.end(), [](const Stamp& a, const Stamp& b) { return a.publish_ns < b.publish_ns; });
  std::vector<double> pose_pub, pose_state, pose_motors;
  for (const auto& p : s.pose) {
    const auto it = std::upper_bound(states.begin(), states.end(), p.publish_ns,
                                     [](std::uint64_t t, const Stamp& st) { return t < st.publish_ns; });
    if (it == states.end()) continue;
    const auto m = motors.find(it->sample_ns);
    if (m == motors.end()) continue;
    pose_pub.push_back(diff(p.publish_ns, p.sample_ns));
    pose_state.push_back(diff(it->publish_ns, p.publish_ns));
    pose_motors.push_back(diff(m->second, p.sample_ns));
  }
  out.pose_chains = pose_motors.size();
  out.pose_publish = latency_stats(std::move(pose_pub));
  out.pose_to_state = latency_stats(std::move(pose_state));
  out.pose_to_motors = latency_stats(std::move(pose_motors));
  return out;
}

PeriodStats period_stats(std::vector<std::uint64_t> t, double rate_hz) {
  PeriodStats out;
  out.nominal_s = rate_hz > 0.0 ? 1.0 / rate_hz : 0.0;
  if (t.size() < 2) return out;
  std::sort(t.begin(), t.end());
  std::vector<double> d;
  d.reserve(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) d.push_back(diff(t[k], t[k - 1]) * 1e-9);
  out.intervals = d.size();
  const double n = static_cast<double>(d.size());
  out.mean_s = std::accumulate(d.begin(), d.end(), 0.0) / n;
  double ss = 0.0;
  for (double x : d) ss += (x - out.mean_s) * (x - out.mean_s);
  out.jitter_s = std::sqrt(ss / n);
  out.late = static_cast<std::size_t>(
      std::count_if(d.begin(), d.end(), [&](double x) { return out.nominal_s > 0.0 && x > 1.5 * out.nominal_s; }));
  std::sort(d.begin(), d.end());
  out.max_s = d.back();
  out.p999_s = nearest_rank(d, 0.999);
  return out;
}

}  // namespace antiswing::bench
