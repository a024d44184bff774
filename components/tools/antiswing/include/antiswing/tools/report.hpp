#pragma once
/// The writers of `antiswing eval`: per-run trace CSV, the per-run summary CSV, the
/// statistics over seeds per controller, the Markdown table (the layout of thesis
/// Table 3.1 plus settling, peak, residual swing, effort), the JSON document and the
/// gnuplot script of the figures. Pure formatting: no simulation here.
#include <array>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "antiswing/tools/graph_flight.hpp"

namespace antiswing::tools {

/// Mean and sample standard deviation of n values (NaN, NaN for n = 0; std 0 for n = 1).
struct Stat {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();
  int n = 0;
};
Stat stat(const std::vector<double>& v);

/// The runs of one controller setting, in seed order.
struct ControllerRuns {
  std::string name;
  std::vector<Metrics> runs;
};

/// Statistics of one controller over its runs: RMS columns, settling time and peak,
/// residual swing and effort over the runs that did not diverge (settling time: over
/// the runs that settled).
struct ControllerSummary {
  std::string name;
  int runs = 0, diverged = 0, settled = 0;
  std::array<Stat, 8> rms;  ///< x, y, z (m), phi, theta, psi, alpha_x, alpha_y (deg)
  Stat settling_time, peak_swing, residual_swing, effort;
};
ControllerSummary summarise(const ControllerRuns& c);

/// What the eval ran.
struct EvalInfo {
  std::string scenario;
  double duration = 0.0;  ///< s, as flown
  int seeds = 0;
  std::uint64_t first_seed = 0;
};

/// The trace of one run: a header line and one line per TraceRow.
void write_trace_csv(std::ostream& os, const RunResult& r);

/// summary.csv: the header line, then one row per run.
void write_summary_header(std::ostream& os);
void write_summary_row(std::ostream& os, const std::string& controller, std::uint64_t seed, const Metrics& m);

/// The Markdown table: a caption line, a blank line, the table.
std::string markdown_table(const EvalInfo& info, const std::vector<ControllerSummary>& summaries);

/// The JSON document (scenario, seeds, first_seed, controllers[...]); non-finite values are null.
std::string results_json(const EvalInfo& info, const std::vector<ControllerSummary>& summaries);

/// The gnuplot script of the three figures (position error, attitude error, swing angles)
/// from `<name>/seed_<seed>.csv` of each controller, run in the output directory.
void write_plot_script(std::ostream& os, const std::vector<std::string>& names, const std::string& title,
                       std::uint64_t seed);

/// Runs `gnuplot plots.gp` in `dir`; logs a warning and returns false when gnuplot is
/// missing or fails.
bool render_plots(const std::filesystem::path& dir);

}  // namespace antiswing::tools
