#pragma once
/// External disturbances of the plant: forces on the payload (the stick push of
/// thesis 3.0.3) and on the vehicle, and the air velocity (fan wind plus seeded
/// turbulence and gusts) that the aerodynamic drag acts on. See docs/model.md.
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "antiswing/config/schema.hpp"
#include "antiswing/math/types.hpp"

namespace antiswing::sim {

/// Disturbance inputs held constant over one integration step (zero-order hold).
struct Disturbance {
  Vector3d f_payload_W = Vector3d::Zero();  ///< external force on the payload, world frame, N
  Vector3d f_body_W = Vector3d::Zero();     ///< external force at the vehicle CoM, world frame, N
  Vector3d tau_body_B = Vector3d::Zero();   ///< external torque on the vehicle, body frame, N m
  Vector3d wind_W = Vector3d::Zero();       ///< air velocity, world frame, m/s (drag acts on v - wind)
};

/// One entry of a scenario's disturbance timeline (also what a sim/command injects).
///   push:      force `force` (N, world) on the payload for t in [t, t + duration)
///   body_push: force `force` (N, world) on the vehicle CoM for t in [t, t + duration)
///   wind:      from t on, steady air velocity `wind` (m/s, world) plus turbulence of
///              standard deviation `turbulence_std` (m/s per axis) and correlation time
///              `turbulence_time` (s); replaces the previous wind event
///   gust:      a (1 - cos) gust of peak air velocity `wind` (m/s) over [t, t + duration)
///   clasp / unclasp: payload attached / released at t (handled by Simulation)
/// The kind of a timeline event (above), by its name in the file.
enum class EventKind { kPush, kBodyPush, kWind, kGust, kClasp, kUnclasp };
inline constexpr std::array<config::EnumName<EventKind>, 6> kEventKindNames{{{EventKind::kPush, "push"},
                                                                             {EventKind::kBodyPush, "body_push"},
                                                                             {EventKind::kWind, "wind"},
                                                                             {EventKind::kGust, "gust"},
                                                                             {EventKind::kClasp, "clasp"},
                                                                             {EventKind::kUnclasp, "unclasp"}}};

struct TimelineEvent {
  EventKind kind = EventKind::kPush;
  double t = 0.0;                              ///< start, s
  double duration = 0.1;                       ///< s (push, body_push, gust)
  std::array<double, 3> force{0.0, 0.0, 0.0};  ///< N, world (push, body_push)
  std::array<double, 3> wind{0.0, 0.0, 0.0};   ///< m/s, world (wind: steady; gust: peak)
  double turbulence_std = 0.0;                 ///< m/s per axis (wind)
  double turbulence_time = 0.5;                ///< s, first-order correlation time (wind)
};

void visit_config(config::Visitor& v, TimelineEvent& e);

/// Seeded turbulence: per axis a first-order Gauss-Markov process (the first-order
/// Dryden-like form dw = -w/T dt + sigma sqrt(2/T) dB), stepped exactly:
///   w_{k+1} = a w_k + sigma sqrt(1 - a^2) n_k,  a = exp(-dt / T),  n_k ~ N(0, 1).
/// Its stationary standard deviation is sigma and its autocorrelation exp(-|tau|/T).
class WindModel {
 public:
  explicit WindModel(std::uint64_t seed);
  /// Sets steady wind (m/s, world), turbulence std (m/s) and correlation time (s, > 0).
  void set(const Vector3d& steady_W, double turbulence_std, double turbulence_time);
  /// Advances the turbulence by dt (s) and returns the air velocity (m/s, world).
  Vector3d step(double dt);
  /// Current air velocity without advancing, m/s.
  Vector3d current() const { return steady_W_ + turbulence_W_; }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Vector3d steady_W_ = Vector3d::Zero();      // m/s
  Vector3d turbulence_W_ = Vector3d::Zero();  // m/s
  double sigma_ = 0.0;                        // m/s
  double time_constant_ = 0.5;                // s
};

/// Evaluates a list of TimelineEvent at time t: pushes, gusts and the wind model.
/// Clasp/unclasp events are reported through `switch_events` for the caller.
class DisturbanceTimeline {
 public:
  DisturbanceTimeline(std::vector<TimelineEvent> events, std::uint64_t seed);
  /// Adds an event at run time (e.g. from sim/command; the caller sets e.t, typically to now).
  void add(const TimelineEvent& e);
  /// Disturbance for the step [t, t + dt): advances the turbulence by dt. Call with
  /// non-decreasing t.
  Disturbance sample(double t, double dt);
  /// Clasp/unclasp events with time <= t not returned before, in time order (each once).
  std::vector<TimelineEvent> take_switch_events(double t);
  /// Removes every event and the wind (reset).
  void clear();
  const std::vector<TimelineEvent>& events() const { return events_; }

 private:
  std::vector<TimelineEvent> events_;
  std::vector<bool> switch_done_;
  WindModel wind_;
  int active_wind_ = -1;  // index of the wind event in force
};

}  // namespace antiswing::sim
