#pragma once
/// Fixed-rate loop of a node with period and overrun statistics.
///
/// Tick k starts at the scheduled time t_k = t_0 + k * period. If the work of a tick ends
/// after the next scheduled start, the tick is an overrun: the missed starts are skipped
/// (no burst of catch-up ticks) and the schedule restarts one period after the end of the work.
/// Statistics are over the measured start-to-start periods.
#include <cstdint>
#include <functional>

#include "antiswing/runtime/clock.hpp"

namespace antiswing::runtime {

/// Statistics of a loop (what component/status reports).
struct LoopStats {
  std::uint64_t iterations = 0;  ///< ticks run
  std::uint64_t overruns = 0;    ///< ticks whose work ended after the next scheduled start
  double period_mean_s = 0.0;    ///< mean measured start-to-start period, s (0 before 2 ticks)
  double period_min_s = 0.0;     ///< smallest measured period, s
  double period_max_s = 0.0;     ///< largest measured period, s
  double period_jitter_s = 0.0;  ///< standard deviation of the measured period, s
};

/// Accumulates start-to-start periods (Welford's online mean and variance).
class PeriodStatistics {
 public:
  /// Records that a tick started at `t_ns`.
  void record_start(std::int64_t t_ns);
  /// Records an overrun.
  void record_overrun() { ++overruns_; }
  LoopStats stats() const;

 private:
  std::uint64_t starts_ = 0;
  std::uint64_t overruns_ = 0;
  std::int64_t last_start_ns_ = 0;  // ns
  double mean_s_ = 0.0;             // s
  double m2_ = 0.0;                 // s^2, sum of squared deviations
  double min_s_ = 0.0;              // s
  double max_s_ = 0.0;              // s
};

/// Runs `step(t_ns)` at `rate_hz` on `clock` until `keep_running()` is false or `max_iterations`
/// (0 = no limit) ticks ran. t_ns is the tick's actual start time read from `clock`.
class FixedRateLoop {
 public:
  /// Throws std::invalid_argument unless 0 < rate_hz <= 100 kHz.
  FixedRateLoop(Clock& clock, double rate_hz);

  void run(const std::function<void(std::int64_t t_ns)>& step, const std::function<bool()>& keep_running,
           std::uint64_t max_iterations = 0);

  /// One tick: waits for the scheduled start, runs `step`, updates the schedule and statistics.
  void tick(const std::function<void(std::int64_t t_ns)>& step);

  double rate_hz() const { return rate_hz_; }
  std::int64_t period_ns() const { return period_ns_; }
  LoopStats stats() const { return stats_.stats(); }

 private:
  Clock& clock_;
  double rate_hz_;            // Hz
  std::int64_t period_ns_;    // ns
  std::int64_t next_ns_ = 0;  // ns, scheduled start of the next tick
  bool started_ = false;
  PeriodStatistics stats_;
};

}  // namespace antiswing::runtime
