#include "antiswing/simulator/disturbance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace antiswing::sim {
namespace {

TEST(WindModel, StationaryStdAndCorrelationTime) {
  WindModel w(42);
  const double sigma = 0.5, T = 0.4, dt = 0.01;
  w.set(Vector3d(0.0, 3.0, 0.0), sigma, T);
  const int n = 400000;
  const int lag = static_cast<int>(T / dt);
  std::vector<double> xs;
  xs.reserve(n);
  double sum_y = 0.0;
  for (int k = 0; k < n; ++k) {
    const Vector3d v = w.step(dt);
    xs.push_back(v.x());
    sum_y += v.y();
  }
  double var = 0.0, cov = 0.0;
  for (int k = 0; k < n; ++k) var += xs[k] * xs[k];
  for (int k = 0; k + lag < n; ++k) cov += xs[k] * xs[k + lag];
  var /= n;
  cov /= (n - lag);
  EXPECT_NEAR(std::sqrt(var), sigma, 0.05 * sigma);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 0.05);
  EXPECT_NEAR(sum_y / n, 3.0, 0.05);  // steady part
}

TEST(WindModel, SameSeedSameSequenceDifferentSeedDifferent) {
  WindModel a(1), b(1), c(2);
  for (auto* w : {&a, &b, &c}) w->set(Vector3d::Zero(), 1.0, 0.5);
  bool differ = false;
  for (int k = 0; k < 100; ++k) {
    const Vector3d va = a.step(0.01), vb = b.step(0.01), vc = c.step(0.01);
    ASSERT_EQ(va, vb);
    differ |= (va != vc);
  }
  EXPECT_TRUE(differ);
}

TimelineEvent push(double t, double dur, Vector3d f) {
  TimelineEvent e;
  e.kind = EventKind::kPush;
  e.t = t;
  e.duration = dur;
  e.force = {f.x(), f.y(), f.z()};
  return e;
}

TEST(DisturbanceTimeline, PushIsActiveOnlyDuringItsWindow) {
  DisturbanceTimeline tl({push(2.0, 0.1, Vector3d(3.0, 0.0, 0.0))}, 1);
  EXPECT_EQ(tl.sample(1.999, 1e-3).f_payload_W, Vector3d::Zero());
  EXPECT_EQ(tl.sample(2.0, 1e-3).f_payload_W, Vector3d(3.0, 0.0, 0.0));
  EXPECT_EQ(tl.sample(2.099, 1e-3).f_payload_W, Vector3d(3.0, 0.0, 0.0));
  EXPECT_EQ(tl.sample(2.1, 1e-3).f_payload_W, Vector3d::Zero());
  EXPECT_EQ(tl.sample(2.05, 1e-3).f_body_W, Vector3d::Zero());
}

TEST(DisturbanceTimeline, WindEventsReplaceEachOtherAndGustsAdd) {
  TimelineEvent w1;
  w1.kind = EventKind::kWind;
  w1.t = 0.0;
  w1.wind = {1.0, 0.0, 0.0};
  TimelineEvent w2 = w1;
  w2.t = 5.0;
  w2.wind = {0.0, 2.0, 0.0};
  TimelineEvent g;
  g.kind = EventKind::kGust;
  g.t = 10.0;
  g.duration = 2.0;
  g.wind = {0.0, 0.0, 4.0};
  DisturbanceTimeline tl({w2, g, w1}, 3);  // unsorted on purpose
  EXPECT_EQ(tl.sample(1.0, 1e-3).wind_W, Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(tl.sample(6.0, 1e-3).wind_W, Vector3d(0.0, 2.0, 0.0));
  const Vector3d mid = tl.sample(11.0, 1e-3).wind_W;
  EXPECT_NEAR(mid.z(), 4.0, 1e-12);  // (1 - cos) peak at mid-gust
  EXPECT_NEAR(tl.sample(10.5, 1e-3).wind_W.z(), 2.0, 1e-12);
  EXPECT_EQ(tl.sample(12.5, 1e-3).wind_W, Vector3d(0.0, 2.0, 0.0));
  TimelineEvent now = w1;
  now.t = 13.0;
  now.wind = {0.0, 0.0, 0.0};
  tl.add(now);
  EXPECT_EQ(tl.sample(13.0, 1e-3).wind_W, Vector3d::Zero());
}

TEST(DisturbanceTimeline, SwitchEventsAreReturnedOnceInOrder) {
  TimelineEvent u;
  u.kind = EventKind::kUnclasp;
  u.t = 3.0;
  TimelineEvent c;
  c.kind = EventKind::kClasp;
  c.t = 6.0;
  DisturbanceTimeline tl({c, u, push(1.0, 0.1, Vector3d::UnitX())}, 1);
  EXPECT_TRUE(tl.take_switch_events(2.9).empty());
  auto a = tl.take_switch_events(3.0);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].kind, EventKind::kUnclasp);
  EXPECT_TRUE(tl.take_switch_events(3.5).empty());
  auto b = tl.take_switch_events(100.0);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].kind, EventKind::kClasp);
}

}  // namespace
}  // namespace antiswing::sim
