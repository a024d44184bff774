#include "antiswing/tools/report.hpp"

#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

namespace antiswing::tools {
namespace {

/// Metric f of every run that did not diverge (settled_only: of every settled run).
std::vector<double> column(const ControllerRuns& c, const std::function<double(const Metrics&)>& f,
                           bool settled_only = false) {
  std::vector<double> v;
  for (const auto& m : c.runs)
    if (!m.diverged && (!settled_only || m.settled)) v.push_back(f(m));
  return v;
}

std::string pm(const Stat& s, int prec) {
  if (s.n == 0) return "-";
  return fmt::format("{:.{}f}±{:.{}f}", s.mean, prec, s.std, prec);
}

nlohmann::ordered_json json_number(double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nullptr; }

nlohmann::ordered_json json_stat(const Stat& s) {
  return {{"mean", json_number(s.mean)}, {"std", json_number(s.std)}, {"n", s.n}};
}

}  // namespace

Stat stat(const std::vector<double>& v) {
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double q = 0;
  for (double x : v) q += (x - m) * (x - m);
  s.mean = m;
  s.std = v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

ControllerSummary summarise(const ControllerRuns& c) {
  ControllerSummary s;
  s.name = c.name;
  s.runs = static_cast<int>(c.runs.size());
  for (const auto& m : c.runs) {
    s.diverged += m.diverged;
    s.settled += m.settled;
  }
  for (std::size_t i = 0; i < 3; ++i) s.rms[i] = stat(column(c, [i](const Metrics& m) { return m.rms_pos[i]; }));
  for (std::size_t i = 0; i < 3; ++i)
    s.rms[3 + i] = stat(column(c, [i](const Metrics& m) { return m.rms_att_deg[i]; }));
  for (std::size_t i = 0; i < 2; ++i)
    s.rms[6 + i] = stat(column(c, [i](const Metrics& m) { return m.rms_swing_deg[i]; }));
  s.settling_time = stat(column(
      c, [](const Metrics& m) { return m.settling_time; }, true));
  s.peak_swing = stat(column(c, [](const Metrics& m) { return m.peak_swing_deg; }));
  s.effort = stat(column(c, [](const Metrics& m) { return m.effort; }));
  s.residual_swing = stat(column(c, [](const Metrics& m) { return m.residual_swing_deg; }));
  return s;
}

void write_trace_csv(std::ostream& os, const RunResult& r) {
  os << "t,ex,ey,ez,phi_deg,theta_deg,psi_err_deg,alpha_x_deg,alpha_y_deg,u1,gamma,kappa0,rho\n";
  for (const auto& row : r.trace)
    os << fmt::format("{:.3f},{:.6f},{:.6f},{:.6f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.6g},{:.6g},{:.6g}\n",
                      row.t, row.e_p.x(), row.e_p.y(), row.e_p.z(), row.att_deg.x(), row.att_deg.y(), row.att_deg.z(),
                      row.swing_deg.x(), row.swing_deg.y(), row.u1, row.gamma, row.kappa0, row.rho);
}

void write_summary_header(std::ostream& os) {
  os << "controller,seed,diverged,t_diverged,reason,rms_x,rms_y,rms_z,rms_phi_deg,rms_theta_deg,rms_psi_deg,"
        "rms_alpha_x_deg,rms_alpha_y_deg,settled,settling_time,peak_swing_deg,effort,residual_swing_deg\n";
}

void write_summary_row(std::ostream& os, const std::string& controller, std::uint64_t seed, const Metrics& m) {
  os << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", controller, seed, m.diverged ? 1 : 0,
                    m.t_diverged, m.divergence_reason, m.rms_pos[0], m.rms_pos[1], m.rms_pos[2], m.rms_att_deg[0],
                    m.rms_att_deg[1], m.rms_att_deg[2], m.rms_swing_deg[0], m.rms_swing_deg[1], m.settled ? 1 : 0,
                    m.settling_time, m.peak_swing_deg, m.effort, m.residual_swing_deg);
}

std::string markdown_table(const EvalInfo& info, const std::vector<ControllerSummary>& summaries) {
  std::ostringstream table;
  table << fmt::format(
      "Scenario {} ({} s), {} seeds from {}; RMS over the run, mean±std over seeds that did not diverge\n\n",
      info.scenario, info.duration, info.seeds, info.first_seed);
  table
      << "| controller | x (m) | y (m) | z (m) | phi (deg) | theta (deg) | psi (deg) | alpha_x (deg) | alpha_y (deg) | "
         "settle <2 deg (s) | settled | peak swing (deg) | residual swing (deg) | effort (rad/s) | diverged |\n";
  table << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : summaries) {
    const auto& s = c.rms;
    table << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {}/{} | {} | {} | {} | {}/{} |\n", c.name,
                         pm(s[0], 3), pm(s[1], 3), pm(s[2], 3), pm(s[3], 2), pm(s[4], 2), pm(s[5], 2), pm(s[6], 2),
                         pm(s[7], 2), pm(c.settling_time, 2), c.settled, c.runs, pm(c.peak_swing, 1),
                         pm(c.residual_swing, 2), pm(c.effort, 1), c.diverged, c.runs);
  }
  return table.str();
}

std::string results_json(const EvalInfo& info, const std::vector<ControllerSummary>& summaries) {
  static constexpr std::array<const char*, 8> kKeys{"x_m",       "y_m",     "z_m",         "phi_deg",
                                                    "theta_deg", "psi_deg", "alpha_x_deg", "alpha_y_deg"};
  nlohmann::ordered_json controllers = nlohmann::ordered_json::array();
  for (const auto& c : summaries) {
    nlohmann::ordered_json rms = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < kKeys.size(); ++i) rms[kKeys[i]] = json_stat(c.rms[i]);
    controllers.push_back({{"name", c.name},
                           {"runs", c.runs},
                           {"diverged", c.diverged},
                           {"settled", c.settled},
                           {"rms", rms},
                           {"settling_time_s", json_stat(c.settling_time)},
                           {"peak_swing_deg", json_stat(c.peak_swing)},
                           {"residual_swing_deg", json_stat(c.residual_swing)},
                           {"effort_rad_s", json_stat(c.effort)}});
  }
  const nlohmann::ordered_json doc{{"scenario", info.scenario},
                                   {"seeds", info.seeds},
                                   {"first_seed", info.first_seed},
                                   {"controllers", controllers}};
  return doc.dump(2) + "\n";
}

void write_plot_script(std::ostream& gp, const std::vector<std::string>& names, const std::string& title,
                       std::uint64_t seed) {
  gp << "# generated by antiswing eval; run in this directory: gnuplot plots.gp\n"
     << "set datafile separator ','\nset terminal pngcairo noenhanced size 820,680 font ',9'\nset grid\n"
     << "set key outside right top\nset xlabel 't (s)'\n";
  auto plot = [&](const std::string& file, const std::string& ttl,
                  const std::vector<std::pair<int, std::string>>& cols) {
    gp << "set output '" << file << "'\n"
       << "set multiplot layout " << cols.size() << ",1 title '" << ttl << " - " << title << " (seed " << seed
       << ")'\n";
    for (const auto& [col, label] : cols) {
      gp << "set ylabel '" << label << "'\nplot ";
      for (std::size_t i = 0; i < names.size(); ++i)
        gp << (i ? ", " : "") << "'" << names[i] << "/seed_" << seed << ".csv' skip 1 using 1:" << col
           << " with lines lw 1.4 dashtype " << (i % 5 + 1) << " title '" << names[i] << "'";
      gp << "\n";
    }
    gp << "unset multiplot\n";
  };
  plot("position_error.png", "Position error", {{2, "x (m)"}, {3, "y (m)"}, {4, "z (m)"}});
  plot("attitude_error.png", "Attitude error", {{5, "phi (deg)"}, {6, "theta (deg)"}, {7, "psi (deg)"}});
  plot("swing_angles.png", "Swing angles", {{8, "alpha_x (deg)"}, {9, "alpha_y (deg)"}});
}

bool render_plots(const std::filesystem::path& dir) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    spdlog::warn("gnuplot not found; plots skipped (data and plots.gp are in {})", dir.string());
    return false;
  }
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot plots.gp";
  if (std::system(cmd.c_str()) != 0) {
    spdlog::warn("gnuplot failed; plots skipped");
    return false;
  }
  return true;
}

}  // namespace antiswing::tools
