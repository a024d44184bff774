#include "antiswing/simulator/disturbance.hpp"

#include <algorithm>
#include <cmath>

namespace antiswing::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
Vector3d vec(const std::array<double, 3>& a) { return Vector3d(a[0], a[1], a[2]); }
bool is_switch(const TimelineEvent& e) { return e.kind == EventKind::kClasp || e.kind == EventKind::kUnclasp; }
}  // namespace

void visit_config(config::Visitor& v, TimelineEvent& e) {
  using config::field;
  config::choice(v, "kind", e.kind, kEventKindNames,
                 "push/body_push: force for a duration; wind: steady + turbulence from t on; gust: (1-cos) gust; "
                 "clasp/unclasp: attach/release the payload");
  field(v, "t", e.t, {.unit = "s", .min = 0.0, .max = 1e5, .description = "start time"});
  field(v, "duration", e.duration, {.unit = "s", .min = 0.0, .max = 1e5, .description = "length of a push or gust"});
  field(v, "force", e.force,
        {.unit = "N",
         .min = -200.0,
         .max = 200.0,
         .description = "push force, world frame (push on the payload, body_push on the vehicle)"});
  field(v, "wind", e.wind,
        {.unit = "m/s",
         .min = -50.0,
         .max = 50.0,
         .description = "air velocity, world frame (wind: steady; gust: peak)"});
  field(v, "turbulence_std", e.turbulence_std,
        {.unit = "m/s", .min = 0.0, .max = 20.0, .description = "turbulence standard deviation per axis (wind)"});
  field(v, "turbulence_time", e.turbulence_time,
        {.unit = "s", .min = 0.01, .max = 100.0, .description = "turbulence correlation time (wind)"});
}

WindModel::WindModel(std::uint64_t seed) : rng_(seed) {}

void WindModel::set(const Vector3d& steady_W, double turbulence_std, double turbulence_time) {
  steady_W_ = steady_W;
  sigma_ = std::max(0.0, turbulence_std);
  time_constant_ = std::max(1e-3, turbulence_time);
  if (sigma_ == 0.0) turbulence_W_.setZero();
}

Vector3d WindModel::step(double dt) {
  if (sigma_ > 0.0 && dt > 0.0) {
    const double a = std::exp(-dt / time_constant_);
    const double b = sigma_ * std::sqrt(1.0 - a * a);
    for (int i = 0; i < 3; ++i) turbulence_W_[i] = a * turbulence_W_[i] + b * normal_(rng_);
  }
  return current();
}

DisturbanceTimeline::DisturbanceTimeline(std::vector<TimelineEvent> events, std::uint64_t seed) : wind_(seed) {
  std::stable_sort(events.begin(), events.end(),
                   [](const TimelineEvent& a, const TimelineEvent& b) { return a.t < b.t; });
  events_ = std::move(events);
  switch_done_.assign(events_.size(), false);
}

void DisturbanceTimeline::add(const TimelineEvent& e) {
  events_.push_back(e);
  switch_done_.push_back(false);
}

void DisturbanceTimeline::clear() {
  events_.clear();
  switch_done_.clear();
  active_wind_ = -1;
  wind_.set(Vector3d::Zero(), 0.0, 1.0);
}

Disturbance DisturbanceTimeline::sample(double t, double dt) {
  Disturbance d;
  // Latest wind event that has started (by start time; ties: the later-added one).
  int latest = -1;
  for (std::size_t i = 0; i < events_.size(); ++i) {
    const auto& e = events_[i];
    if (e.kind == EventKind::kWind && e.t <= t && (latest < 0 || e.t >= events_[static_cast<std::size_t>(latest)].t))
      latest = static_cast<int>(i);
  }
  if (latest != active_wind_) {
    active_wind_ = latest;
    if (latest >= 0) {
      const auto& e = events_[static_cast<std::size_t>(latest)];
      wind_.set(vec(e.wind), e.turbulence_std, e.turbulence_time);
    } else {
      wind_.set(Vector3d::Zero(), 0.0, 1.0);
    }
  }
  d.wind_W = wind_.step(dt);
  for (const auto& e : events_) {
    const bool active = t >= e.t && t < e.t + e.duration;
    if (!active) continue;
    if (e.kind == EventKind::kPush) d.f_payload_W += vec(e.force);
    if (e.kind == EventKind::kBodyPush) d.f_body_W += vec(e.force);
    if (e.kind == EventKind::kGust && e.duration > 0.0)
      d.wind_W += vec(e.wind) * 0.5 * (1.0 - std::cos(2.0 * kPi * (t - e.t) / e.duration));
  }
  return d;
}

std::vector<TimelineEvent> DisturbanceTimeline::take_switch_events(double t) {
  std::vector<TimelineEvent> out;
  for (std::size_t i = 0; i < events_.size(); ++i) {
    if (is_switch(events_[i]) && !switch_done_[i] && events_[i].t <= t) {
      switch_done_[i] = true;
      out.push_back(events_[i]);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const TimelineEvent& a, const TimelineEvent& b) { return a.t < b.t; });
  return out;
}

}  // namespace antiswing::sim
