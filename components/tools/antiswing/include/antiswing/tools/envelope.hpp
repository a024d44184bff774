#pragma once
/// The envelope evaluation (`antiswing eval --envelope FILE`, docs/eval.md "envelope"):
/// Monte Carlo over plant parameters, sensor and command-path delays, control rates and
/// disturbance sequences, with every controller configured from its nominal settings only
/// (the controller files are never changed per case; only the plant and the sensors are).
///
/// Case k of an envelope file is drawn from its own generator seeded with
/// derive_seed(first_seed + k, 99) and flown with simulator seed first_seed + k: a tuning
/// envelope and an evaluation envelope with disjoint first_seed ranges share no draw.
#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "antiswing/config/schema.hpp"
#include "antiswing/control/factory.hpp"
#include "antiswing/simulator/scenario.hpp"
#include "antiswing/simulator/vehicle_params.hpp"
#include "antiswing/tools/graph_flight.hpp"

namespace antiswing::tools {

/// Ranges of the draws ([lo, hi], uniform unless stated).
struct EnvelopeRanges {
  std::array<double, 2> payload_mass{0.05, 0.5};           ///< kg (classes without payload: none)
  std::array<double, 2> cable_length{0.3, 1.2};            ///< m
  std::array<double, 2> vehicle_mass_scale{0.8, 1.2};      ///< x nominal M_q
  std::array<double, 2> inertia_scale{0.8, 1.2};           ///< x nominal J, per axis
  std::array<double, 2> rotor_time_constant{0.015, 0.05};  ///< s
  std::array<double, 2> imu_latency{0.001, 0.015};         ///< s
  std::array<double, 2> swing_latency{0.002, 0.015};       ///< s
  std::array<double, 2> mocap_latency{0.005, 0.03};        ///< s
  std::array<double, 2> command_latency{0.0, 0.01};        ///< s, before the extra control periods
  std::array<double, 2> extra_periods{1.0, 2.0};   ///< whole control periods added to the command path (integer draw)
  std::array<double, 2> mocap_dropout{0.0, 0.05};  ///< per-frame dropout probability
  std::array<double, 2> mocap_burst_probability{0.0, 0.01};  ///< per frame: a burst starts
  int mocap_burst_frames = 30;                               ///< longest burst, frames
  std::array<double, 2> wind_speed{0.0, 5.0};                ///< m/s, horizontal, any direction
  std::array<double, 2> turbulence{0.0, 0.5};                ///< m/s std per axis
  std::array<double, 2> push_impulse{0.05, 0.5};             ///< N s (thesis: 0.25)
  std::array<double, 2> push_duration{0.1, 0.3};             ///< s
  /// Largest velocity change of the payload by one push on a cable of push_reference_cable,
  /// m/s: the drawn impulse is capped at push_max_dv * sqrt(L / push_reference_cable) *
  /// payload mass (twice the thesis's 0.25 N s on 0.2 kg = 2.5 m/s on its 0.6 m cable). The
  /// sqrt(L) keeps dv / sqrt(g L), i.e. the swing amplitude a push gives a free pendulum
  /// (~62 deg at the cap), the same on every cable. Without the cap 0.5 N s on a 0.05-0.1 kg
  /// payload (5-10 m/s), or 2.5 m/s on a 0.3 m cable, throws the payload over the top by
  /// itself, whatever the vehicle does. 0: no cap.
  double push_max_dv = 2.5;
  double push_reference_cable = 0.6;              ///< m, cable length at which push_max_dv applies unscaled
  std::array<double, 2> gust_peak{1.0, 5.0};      ///< m/s
  std::array<double, 2> gust_duration{0.5, 2.0};  ///< s
  std::vector<double> rates_hz{120.0, 200.0, 250.0, 500.0, 1000.0};  ///< control rates, drawn uniformly
};
void visit_config(config::Visitor& v, EnvelopeRanges& c);

/// Relative frequencies of the disturbance sequences.
struct EnvelopeClasses {
  double hover_empty = 1.0;            ///< no payload, wind, one gust (duration hover_empty_duration)
  double clasp = 1.0;                  ///< no payload, clasp, maybe a push later
  double unclasp = 1.0;                ///< payload, a push, unclasp at a random swing phase
  double pushes = 2.0;                 ///< payload, one to three pushes from any direction
  double gust = 1.0;                   ///< payload, a gust, maybe a push
  double hover_empty_duration = 60.0;  ///< s
  double settle_window = 8.0;          ///< s flown after the last disturbance (other classes)
};
void visit_config(config::Visitor& v, EnvelopeClasses& c);

struct EnvelopeConfig {
  std::string name = "envelope";
  std::string description;
  bool evaluation = true;                            ///< false: a tuning envelope (never report results on it)
  std::string vehicle = "config/vehicle/q450.yaml";  ///< nominal vehicle, relative to the root
  std::uint64_t first_seed = 0;
  int cases = 100;
  double sim_rate_hz = 1000.0;
  /// Every corner_every-th case (index + 1 divisible by it) is a delay corner: its class and
  /// disturbances are drawn as usual, then the loop's slowest, latest, lightest end of the
  /// ranges is set (the lowest rate, every latency and extra_periods at their maximum, the
  /// slowest rotors, the lightest vehicle and inertia). 0: none. A vertex check for a search:
  /// no random draw of a few cases reaches that corner.
  int corner_every = 0;
  /// How far a corner goes from its draw towards that end, 0..1: every latency, the rotor
  /// time constant, the vehicle mass and inertia are drawn + corner_depth (end - drawn); the
  /// rate is the lowest either way. 1 (default): the end itself. A partial corner (0.8 is
  /// seed 48 of the evaluation envelope) is a case a search can still fly.
  double corner_depth = 1.0;
  /// Every swing_corner_every-th case is a swing corner: the shortest cable, the heaviest
  /// payload and the lightest vehicle (the fastest pendulum with the largest mass ratio), set
  /// before its disturbances are drawn, so that the push cap (push_max_dv) is this plant's;
  /// moved corner_depth of the way from the draw. No other draw changes. 0: none.
  int swing_corner_every = 0;
  EnvelopeRanges ranges;
  EnvelopeClasses classes;
};
void visit_config(config::Visitor& v, EnvelopeConfig& c);

/// One drawn case: the plant, the scenario (sensors, command latency, events), the rate.
struct EnvelopeCase {
  int index = 0;
  std::uint64_t seed = 0;
  std::string kind;  ///< the class
  sim::VehicleParams vehicle;
  sim::Scenario scenario;
  double rate_hz = 250.0;
  double t_last_end = 0.0;  ///< end of the last disturbance, s
  bool payload_at_end = true;
  bool corner = false;        ///< a delay corner (EnvelopeConfig::corner_every)
  bool swing_corner = false;  ///< a swing corner (EnvelopeConfig::swing_corner_every)
  std::string summary;        ///< one line: the draws that matter
};

/// Draws case `index` (0-based) of `env` around the nominal vehicle.
EnvelopeCase draw_case(const EnvelopeConfig& env, const sim::VehicleParams& nominal, int index);

/// What one case is judged by (true state).
struct CaseMetrics {
  bool diverged = false;
  double t_diverged = std::numeric_limits<double>::quiet_NaN();  ///< s
  std::string reason;
  double max_tilt_deg = 0.0;    ///< max acos(cos phi cos theta), deg
  double altitude_loss = 0.0;   ///< max(z_sp - z), m
  double peak_swing_deg = 0.0;  ///< max ||alpha|| from the last disturbance's start, deg
  bool has_swing = true;        ///< payload attached at the end (settling defined)
  /// Time after the last disturbance ends until ||alpha - alpha_ref|| stays below 2 deg
  /// (alpha_ref: mean over the last 1 s), s; NaN if it never stays below.
  double settling = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 3> rms_pos{};        ///< m
  std::array<double, 3> rms_att_deg{};    ///< deg
  std::array<double, 2> rms_swing_deg{};  ///< deg
  double effort = 0.0;                    ///< RMS rotor-speed deviation from hover, rad/s
  double max_kappa = 0.0;                 ///< max kappa_hat_i over the run (anti-swing laws)
  double max_pos_err = 0.0;               ///< m
  /// The wind floor (WindFloor, metrics.hpp) of the case: the largest ||floor - floor_ref|| from
  /// kSettleGoal after the last disturbance's end on, deg, floor_ref its mean over the last 1 s
  /// (as settling's alpha_ref). Above kSettleDeg the air alone keeps a payload hung from a point
  /// held still off the settled band: the case is wind-bound. NaN: no payload at the end, or
  /// diverged.
  double wind_floor_deg = std::numeric_limits<double>::quiet_NaN();
};

/// The product's settling goal (issue 11): the swing below kSettleDeg within this after the
/// last disturbance, s.
inline constexpr double kSettleGoal = 3.0;
/// A case whose wind floor leaves the settled band (wind_floor_deg > kSettleDeg).
bool wind_bound(const CaseMetrics& m);

/// Flies one case with one controller setting.
/// `run`: the graph flown and where it is (root, graph), `mcap` (non-empty: the flight's bus
/// traffic is written there) and `trace_rate_hz`; its other fields are not used. `trace`
/// non-null: the flight's trace rows are appended to it at `run.trace_rate_hz`.
CaseMetrics run_case(const EnvelopeCase& c, const std::string& name, const control::ControllerConfig& cfg,
                     const RunOptions& run = {}, std::vector<TraceRow>* trace = nullptr);

/// Scalar cost of a case for the search (docs/eval.md; the formula: case_cost_formula()).
/// Effort (rad/s) is in it because a chattering attitude loop behind the delays is a failure
/// even where it does not diverge; diverged: 200 + 100 (1 - t_div/T) instead.
double case_cost(const CaseMetrics& m, const EnvelopeCase& c);
/// case_cost as one line of text, for reports and the header of a tuned file.
std::string case_cost_formula();

/// The per-controller Markdown report of an envelope run.
std::string envelope_report(const EnvelopeConfig& env, const std::vector<EnvelopeCase>& cases,
                            const std::vector<std::pair<std::string, std::vector<CaseMetrics>>>& results);

/// One CSV row per (controller, case).
std::string envelope_csv(const std::vector<EnvelopeCase>& cases,
                         const std::vector<std::pair<std::string, std::vector<CaseMetrics>>>& results);

}  // namespace antiswing::tools
