// Functional tests of ControllerNode on the FakeBus: a recording core checks what the node hands
// to the controller (set-point, dt, saturation); the real anti_swing core checks the wrench.
#include "antiswing/controller_node/controller_node.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <sstream>
#include "antiswing/bus/fake_bus.hpp"
#include "antiswing/config/doc_writer.hpp"
#include "antiswing/config/yaml_loader.hpp"

namespace antiswing::controller_node {
namespace {

namespace fs = std::filesystem;
namespace topics = bus::topics;
using runtime::Health;

constexpr std::int64_t kMs = 1'000'000;  // ns
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Records every update; returns a wrench that encodes the set-point (u1 = 10 + z_sp).
class SpyController final : public control::Controller {
 public:
  struct Call {
    State8 x;
    Setpoint sp;
    double dt;
    control::SaturationFeedback sat;
  };
  std::vector<Call>* calls;
  int* resets;
  SpyController(std::vector<Call>* c, int* r) : calls(c), resets(r) {}
  std::optional<Wrench> update(const State8& x, const Setpoint& sp, double dt,
                               const control::SaturationFeedback& sat) override {
    calls->push_back({x, sp, dt, sat});
    ++status_.steps;
    Wrench w;
    w.u1 = 10.0 + sp.p_WB.z();
    w.tau_B = Vector3d(sp.p_WB.x(), sp.p_WB.y(), sp.psi);
    return w;
  }
  void reset() override { ++*resets; }
  [[nodiscard]] control::ControllerStatus status() const override { return status_; }
  [[nodiscard]] std::string name() const override { return "spy"; }

 private:
  control::ControllerStatus status_;
};

msg::VehicleState state(std::uint64_t ts_ns, const Vector3d& p = Vector3d(0, 0, 1)) {
  msg::VehicleState s;
  s.timestamp_sample(ts_ns);
  s.timestamp(ts_ns);
  std::array<double, 8> q{};
  q[0] = p.x();
  q[1] = p.y();
  q[2] = p.z();
  s.q(q);
  s.qd(std::array<double, 8>{});
  s.pose_valid(true);
  s.swing_valid(true);
  s.valid(true);
  return s;
}

msg::SafetyStatus safety(std::uint8_t st) {
  msg::SafetyStatus s;
  s.state(st);
  return s;
}

msg::MixerStatus mixer(std::uint8_t st) {
  msg::MixerStatus m;
  m.state(st);
  return m;
}

msg::Setpoint setpoint(double x, double y, double z, double psi) {
  msg::Setpoint s;
  s.p_WB({x, y, z});
  s.psi(psi);
  return s;
}

control::ControllerConfig anti_swing_gains() {
  return config::load_file<control::ControllerConfig>(fs::path(ANTISWING_SOURCE_DIR) /
                                                      "config/controller/anti_swing.yaml");
}

class SpyNode : public ::testing::Test {
 protected:
  /// A node whose mixer reports ARMED (the core is not held at rest: rest_until_armed).
  void make(const ControllerNodeConfig& c = {}) {
    cfg = c;
    node = std::make_unique<ControllerNode>(bus, cfg, std::make_unique<SpyController>(&calls, &resets));
    bus.inject(topics::kMixerStatus, mixer(msg::MIXER_ARMED));
  }
  /// Injects a state with timestamp_sample ts and steps the node at node time t.
  void feed(std::int64_t t, std::uint64_t ts, const Vector3d& p = Vector3d(0, 0, 1)) {
    bus.inject(topics::kVehicleState, state(ts, p));
    node->step(t);
  }
  std::size_t wrenches() const { return bus.published(topics::kControlWrench).size(); }

  bus::FakeBus bus;
  ControllerNodeConfig cfg;
  std::vector<SpyController::Call> calls;
  int resets = 0;
  std::unique_ptr<ControllerNode> node;
};

// ---- with the real anti_swing core -------------------------------------------------------

TEST(ControllerNodeReal, PublishesAWrenchAndStatusForAValidState) {
  bus::FakeBus bus;
  ControllerNode node(bus, ControllerNodeConfig{}, anti_swing_gains());
  node.step(0);
  EXPECT_FALSE(bus.last_published(topics::kControlWrench).has_value()) << "no state, no wrench";
  bus.inject(topics::kVehicleState, state(3 * kMs));
  node.step(4 * kMs);
  const auto w = bus.last_published(topics::kControlWrench);
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->timestamp_sample(), 3 * kMs);
  EXPECT_EQ(w->timestamp(), static_cast<std::uint64_t>(4 * kMs));
  EXPECT_EQ(bus::get_text(w->controller_id()), "anti_swing");
  // At the hover set-point: about the weight of vehicle + payload (gravity_ff_mass 1.7 kg).
  EXPECT_NEAR(w->u1(), 1.7 * 9.81, 2.0);
  for (double t : w->tau_B()) EXPECT_TRUE(std::isfinite(t));
  const auto st = bus.last_published(topics::kControlStatus);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->timestamp_sample(), 3 * kMs);
  EXPECT_GT(st->rho(), 0.0);
  EXPECT_GT(st->gamma(), 0.0);
  EXPECT_EQ(st->rejected_inputs(), 0u);
  EXPECT_EQ(node.controller().status().steps, 1u);
}

// control/status carries the cable length the swing schedule (2.6''') is read at: its nominal
// until a swing reveals the cable; 0 for a setting without a schedule.
TEST(ControllerNodeReal, StatusCarriesTheCableLengthOfTheSwingSchedule) {
  for (const bool scheduled : {false, true}) {
    auto gains = anti_swing_gains();
    auto& s = gains.anti_swing.swing_schedule;
    s = {};
    if (scheduled) {
      s.cable = {0.3, 1.2};
      s.upsilon_u = {0.02, 0.01};
      s.gamma_u = {-0.03, 0.01};
      s.estimate.nominal = 0.8;
    }
    bus::FakeBus bus;
    ControllerNode node(bus, ControllerNodeConfig{}, gains);
    bus.inject(topics::kVehicleState, state(3 * kMs));
    node.step(4 * kMs);
    const auto st = bus.last_published(topics::kControlStatus);
    ASSERT_TRUE(st.has_value());
    EXPECT_DOUBLE_EQ(st->cable_length(), scheduled ? 0.8 : 0.0);
  }
}

TEST(ControllerNodeReal, SetpointAboveRaisesThrustAndSetpointAheadTiltsForward) {
  bus::FakeBus bus;
  ControllerNode node(bus, ControllerNodeConfig{}, anti_swing_gains());
  bus.inject(topics::kVehicleState, state(1 * kMs));
  node.step(0);
  const double u1_hover = bus.last_published(topics::kControlWrench)->u1();
  bus.inject(topics::kSetpoint, setpoint(0.0, 0.0, 2.0, 0.0));
  bus.inject(topics::kVehicleState, state(5 * kMs));
  node.step(4 * kMs);
  EXPECT_GT(bus.last_published(topics::kControlWrench)->u1(), u1_hover + 0.5);
  bus.inject(topics::kSetpoint, setpoint(1.0, 0.0, 1.0, 0.0));
  bus.inject(topics::kVehicleState, state(9 * kMs));
  node.step(8 * kMs);
  // Forward (+X) needs a positive pitch: desired theta > 0, and a positive tau_y at level attitude.
  EXPECT_GT(node.controller().status().attitude_desired.y(), 0.01);
  EXPECT_GT(bus.last_published(topics::kControlWrench)->tau_B()[1], 0.0);
}

TEST(ControllerNodeReal, NonFiniteOrInvalidStateIsRejectedCountedAndNothingPublished) {
  bus::FakeBus bus;
  ControllerNodeConfig cfg;
  cfg.status_period_s = 0.01;
  ControllerNode node(bus, cfg, anti_swing_gains());
  bus.inject(topics::kVehicleState, state(1 * kMs));
  node.step(0);
  ASSERT_EQ(bus.published(topics::kControlWrench).size(), 1u);

  auto nan_q = state(2 * kMs);
  auto q = nan_q.q();
  q[3] = kNaN;
  nan_q.q(q);
  auto inf_qd = state(3 * kMs);
  auto qd = inf_qd.qd();
  qd[7] = -kInf;
  inf_qd.qd(qd);
  auto invalid = state(4 * kMs);
  invalid.valid(false);
  std::int64_t t = 0;
  for (const auto& bad : {nan_q, inf_qd, invalid}) {
    t += 4 * kMs;
    bus.inject(topics::kVehicleState, bad);
    node.step(t);
  }
  EXPECT_EQ(bus.published(topics::kControlWrench).size(), 1u) << "no wrench for a rejected state";
  EXPECT_EQ(node.controller().status().steps, 1u) << "the core never saw them";
  EXPECT_EQ(node.stats().rejected_states, 3u);
  EXPECT_EQ(bus.last_published(topics::kControlStatus)->rejected_inputs(), 3u);
  t += 20 * kMs;
  node.step(t);
  const auto hb = bus.last_published(topics::kComponentStatus);
  ASSERT_TRUE(hb.has_value());
  EXPECT_EQ(hb->rejected_inputs(), 3u);
  EXPECT_EQ(hb->health(), msg::HEALTH_DEGRADED);

  // A valid state afterwards is used again; dt spans from the last accepted one (1 ms -> 5 ms).
  bus.inject(topics::kVehicleState, state(5 * kMs));
  node.step(t + 4 * kMs);
  EXPECT_EQ(bus.published(topics::kControlWrench).size(), 2u);
  EXPECT_DOUBLE_EQ(node.last_dt(), 0.004);
  // Health back to OK once state_timeout_s passed without a rejection.
  node.step(t + 4 * kMs + 50 * kMs);
  bus.inject(topics::kVehicleState, state(200 * kMs));
  node.step(t + 4 * kMs + 150 * kMs);
  EXPECT_EQ(bus.last_published(topics::kComponentStatus)->health(), msg::HEALTH_OK);
}

TEST(ControllerNodeReal, KillPublishesZeroWrenchEveryTickAndResetsTheCore) {
  bus::FakeBus bus;
  ControllerNode node(bus, ControllerNodeConfig{}, anti_swing_gains());
  for (int k = 0; k < 50; ++k) {
    bus.inject(topics::kVehicleState, state(static_cast<std::uint64_t>(k + 1) * 4 * kMs, Vector3d(0.2, 0, 0.8)));
    node.step(k * 4 * kMs);
  }
  ASSERT_NE(node.controller().status().kappa_hat[0], anti_swing_gains().anti_swing.kappa_hat0[0]);
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_KILL));
  const std::size_t before = bus.published(topics::kControlWrench).size();
  node.step(200 * kMs);  // no new state
  node.step(204 * kMs);
  const auto ws = bus.published(topics::kControlWrench);
  ASSERT_EQ(ws.size(), before + 2);
  for (std::size_t i = before; i < ws.size(); ++i) {
    EXPECT_EQ(ws[i].u1(), 0.0);
    for (double v : ws[i].tau_B()) EXPECT_EQ(v, 0.0);
    EXPECT_EQ(bus::get_text(ws[i].controller_id()), "kill");
  }
  EXPECT_EQ(node.mode(), Mode::kKill);
  EXPECT_EQ(node.controller().status().kappa_hat[0], anti_swing_gains().anti_swing.kappa_hat0[0])
      << "reset on entering KILL";
}

// The adaptive law integrates ||r|| (2.20a): on the ground, 0.2 m below and beside the
// set-point, a core that ran while disarmed would arm with kappa_hat wound up. It rests (is
// reset before every update) until the mixer reports ARMED, and again in the mixer's failsafe.
TEST(ControllerNodeReal, TheCoreRestsUntilTheMixerIsArmedAndInItsFailsafe) {
  const auto run = [](bool rest) {
    bus::FakeBus bus;
    ControllerNodeConfig c;
    c.rest_until_armed = rest;
    auto node = std::make_unique<ControllerNode>(bus, c, anti_swing_gains());
    bus.inject(topics::kMixerStatus, mixer(msg::MIXER_DISARMED));
    std::vector<double> kappa;  // kappa_hat_0 after each state
    for (int k = 0; k < 500; ++k) {
      if (k == 250) bus.inject(topics::kMixerStatus, mixer(msg::MIXER_ARMED));
      if (k == 400) bus.inject(topics::kMixerStatus, mixer(msg::MIXER_FAILSAFE));
      bus.inject(topics::kVehicleState, state(static_cast<std::uint64_t>(k + 1) * 4 * kMs, Vector3d(0.2, 0, 0.8)));
      node->step(static_cast<std::int64_t>(k + 1) * 4 * kMs);
      kappa.push_back(node->controller().status().kappa_hat[0]);
    }
    return std::make_pair(kappa, node->stats().rested_updates);
  };
  const auto [rested, n_rested] = run(true);
  const auto [always, n_always] = run(false);
  EXPECT_EQ(n_rested, 250u + 100u);
  EXPECT_EQ(n_always, 0u);
  // At rest every update starts from the initial gains: the same one-step value throughout.
  for (int k = 1; k < 250; ++k) ASSERT_EQ(rested[k], rested[0]) << k;
  for (int k = 400; k < 500; ++k) ASSERT_EQ(rested[k], rested[0]) << "mixer FAILSAFE: at rest again, " << k;
  // Armed, it integrates from there; without the rest it had integrated on the ground.
  EXPECT_GT(rested[399], rested[0] * 1.5);
  EXPECT_GT(always[249], rested[249] * 1.5) << "without the rest, 1 s on the ground winds kappa_hat up";
}

// ---- with the recording core -------------------------------------------------------------

TEST_F(SpyNode, RepeatedSampleIsNotReusedAndDtComesFromTimestampSample) {
  make();
  feed(1'000 * kMs, 1'000 * kMs);
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_DOUBLE_EQ(calls[0].dt, 1.0 / 250.0) << "first state: the nominal period";
  feed(1'004 * kMs, 1'000 * kMs);  // the same sample again
  EXPECT_EQ(calls.size(), 1u);
  EXPECT_EQ(wrenches(), 1u);
  EXPECT_EQ(node->stats().duplicates, 1u);
  EXPECT_EQ(node->stats().rejected_inputs(), 0u) << "a repeat is not an error";
  // Node ticks every 4 ms, samples 3 ms apart: dt follows the samples, not the loop.
  feed(1'008 * kMs, 1'003 * kMs);
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_NEAR(calls[1].dt, 0.003, 1e-12);
  feed(1'012 * kMs, 1'010 * kMs);
  EXPECT_NEAR(calls[2].dt, 0.007, 1e-12);
}

TEST_F(SpyNode, DtIsClampedToMaxDt) {
  ControllerNodeConfig c;
  c.max_dt_s = 0.01;
  c.state_timeout_s = 1.0;
  make(c);
  feed(0, 0);
  feed(4 * kMs, 9 * kMs);
  EXPECT_NEAR(calls.back().dt, 0.009, 1e-12);
  EXPECT_EQ(node->stats().dt_clamped, 0u);
  feed(509 * kMs, 509 * kMs);  // a 0.5 s gap in the samples
  EXPECT_DOUBLE_EQ(calls.back().dt, 0.01);
  EXPECT_EQ(node->stats().dt_clamped, 1u);
}

TEST_F(SpyNode, OlderSampleIsRejected) {
  make();
  feed(100 * kMs, 100 * kMs);
  feed(104 * kMs, 90 * kMs);
  EXPECT_EQ(calls.size(), 1u);
  EXPECT_EQ(node->stats().rejected_states, 1u);
  EXPECT_EQ(bus.last_published(topics::kControlStatus)->rejected_inputs(), 1u);
}

TEST_F(SpyNode, HoverSetpointUntilOneArrivesThenTheSetpointIsFollowed) {
  ControllerNodeConfig c;
  c.hover_p_WB = {0.5, -0.5, 1.5};
  c.hover_psi = 0.25;
  make(c);
  feed(0, 4 * kMs);
  EXPECT_EQ(calls.back().sp.p_WB, Vector3d(0.5, -0.5, 1.5));
  EXPECT_EQ(calls.back().sp.psi, 0.25);
  bus.inject(topics::kSetpoint, setpoint(1.0, 2.0, 3.0, -0.5));
  feed(4 * kMs, 8 * kMs);
  EXPECT_EQ(calls.back().sp.p_WB, Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(calls.back().sp.psi, -0.5);
  EXPECT_EQ(bus.last_published(topics::kControlWrench)->u1(), 13.0) << "the wrench of that set-point";
  // A non-finite set-point is rejected and counted; the previous one stays.
  bus.inject(topics::kSetpoint, setpoint(kNaN, 0.0, 1.0, 0.0));
  feed(8 * kMs, 12 * kMs);
  EXPECT_EQ(calls.back().sp.p_WB, Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(node->stats().rejected_setpoints, 1u);
  EXPECT_EQ(bus.last_published(topics::kControlStatus)->rejected_inputs(), 1u);
}

TEST_F(SpyNode, FailsafeHoldsTheLatchedXYAndDescendsAtTheConfiguredRateToTheLandingHeight) {
  ControllerNodeConfig c;
  c.failsafe_descent_rate = 0.4;
  c.failsafe_landing_height = 0.2;
  make(c);
  bus.inject(topics::kSetpoint, setpoint(3.0, 3.0, 3.0, 1.0));
  feed(1'000 * kMs, 1'000 * kMs, Vector3d(0.5, -0.3, 2.0));
  EXPECT_EQ(calls.back().sp.p_WB, Vector3d(3.0, 3.0, 3.0));
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_FAILSAFE));
  // The vehicle keeps drifting; the latched x, y do not follow it.
  std::int64_t t = 1'000 * kMs;
  std::uint64_t ts = 1'000 * kMs;
  for (int k = 1; k <= 1250; ++k) {  // 5 s of samples at 250 Hz
    t += 4 * kMs;
    ts += 4 * kMs;
    const double drift = 0.001 * k;
    feed(t, ts, Vector3d(0.6 + drift, -0.2 - drift, 2.0 - 0.0003 * k));
    if (k == 100) bus.inject(topics::kSetpoint, setpoint(-3.0, -3.0, 5.0, 0.0));    // ignored in FAILSAFE
    if (k == 200) bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_FAILSAFE));  // repeated: no re-latch
  }
  EXPECT_EQ(node->mode(), Mode::kFailsafe);
  ASSERT_EQ(calls.size(), 1251u);
  const Setpoint first = calls[1].sp;
  EXPECT_EQ(first.p_WB.x(), 0.6 + 0.001);
  EXPECT_EQ(first.p_WB.y(), -0.2 - 0.001);
  EXPECT_NEAR(first.p_WB.z(), 2.0 - 0.0003, 1e-12);
  for (std::size_t k = 1; k < calls.size(); ++k) {
    const Setpoint& sp = calls[k].sp;
    EXPECT_EQ(sp.p_WB.x(), first.p_WB.x());
    EXPECT_EQ(sp.p_WB.y(), first.p_WB.y());
    EXPECT_EQ(sp.psi, 0.0) << "yaw held at the measured yaw (0), not the set-point's 1.0";
    const double elapsed = 0.004 * static_cast<double>(k - 1);
    EXPECT_NEAR(sp.p_WB.z(), std::max(0.2, first.p_WB.z() - 0.4 * elapsed), 1e-9) << "k = " << k;
  }
  EXPECT_NEAR(calls.back().sp.p_WB.z(), 0.2, 1e-12) << "held at the landing height";
  // Back to NOMINAL: the set-point topic again.
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_NOMINAL));
  feed(t + 4 * kMs, ts + 4 * kMs);
  EXPECT_EQ(calls.back().sp.p_WB, Vector3d(-3.0, -3.0, 5.0));
  // A second FAILSAFE latches anew.
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_FAILSAFE));
  feed(t + 8 * kMs, ts + 8 * kMs, Vector3d(1.0, 1.0, 1.0));
  EXPECT_EQ(calls.back().sp.p_WB, Vector3d(1.0, 1.0, 1.0));
}

TEST_F(SpyNode, FailsafeBelowTheLandingHeightDoesNotClimb) {
  ControllerNodeConfig c;
  c.failsafe_landing_height = 0.5;
  make(c);
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_FAILSAFE));
  feed(0, 4 * kMs, Vector3d(0, 0, 0.3));
  feed(4 * kMs, 8 * kMs, Vector3d(0, 0, 0.3));
  EXPECT_EQ(calls.back().sp.p_WB.z(), 0.3);
}

TEST_F(SpyNode, WarningTracksTheSetpointAndUnknownSafetyStateIsFailsafe) {
  make();
  bus.inject(topics::kSetpoint, setpoint(1.0, 0.0, 1.0, 0.0));
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_WARNING));
  feed(0, 4 * kMs, Vector3d(0, 0, 1));
  EXPECT_EQ(node->mode(), Mode::kTrack);
  EXPECT_EQ(calls.back().sp.p_WB, Vector3d(1.0, 0.0, 1.0));
  bus.inject(topics::kSafetyStatus, safety(17));
  feed(4 * kMs, 8 * kMs, Vector3d(0, 0, 1));
  EXPECT_EQ(node->mode(), Mode::kFailsafe);
  EXPECT_EQ(calls.back().sp.p_WB.x(), 0.0);
}

TEST_F(SpyNode, KillDoesNotStepTheCoreAndNominalResumes) {
  make();
  feed(0, 4 * kMs);
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_KILL));
  feed(4 * kMs, 8 * kMs);
  feed(8 * kMs, 12 * kMs);
  EXPECT_EQ(calls.size(), 1u);
  EXPECT_EQ(resets, 1);
  EXPECT_EQ(wrenches(), 3u);
  EXPECT_EQ(bus.last_published(topics::kControlWrench)->u1(), 0.0);
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_NOMINAL));
  feed(12 * kMs, 16 * kMs);
  EXPECT_EQ(calls.size(), 2u);
  EXPECT_NEAR(calls.back().dt, 0.004, 1e-12) << "states during KILL kept the dt bookkeeping";
  EXPECT_EQ(bus.last_published(topics::kControlWrench)->u1(), 11.0);
}

TEST_F(SpyNode, StaleStateStopsTheWrenchDegradesHealthAndCountsOneEpisode) {
  ControllerNodeConfig c;
  c.state_timeout_s = 0.05;
  c.status_period_s = 0.01;
  make(c);
  feed(0, 4 * kMs);
  ASSERT_EQ(wrenches(), 1u);
  EXPECT_EQ(bus.last_published(topics::kComponentStatus)->health(), msg::HEALTH_OK);
  for (std::int64_t t = 4 * kMs; t <= 200 * kMs; t += 4 * kMs) node->step(t);
  EXPECT_TRUE(node->stale());
  EXPECT_EQ(wrenches(), 1u) << "no new wrench while stale";
  EXPECT_EQ(node->stats().stale_episodes, 1u) << "one episode, however long";
  EXPECT_EQ(bus.last_published(topics::kComponentStatus)->health(), msg::HEALTH_DEGRADED);
  EXPECT_EQ(bus.last_published(topics::kComponentStatus)->rejected_inputs(), 1u);
  EXPECT_EQ(bus.last_published(topics::kControlStatus)->rejected_inputs(), 1u);
  feed(204 * kMs, 208 * kMs);
  EXPECT_FALSE(node->stale());
  EXPECT_EQ(wrenches(), 2u);
  EXPECT_DOUBLE_EQ(calls.back().dt, c.max_dt_s) << "the gap's dt is clamped";
  node->step(300 * kMs);
  node->step(304 * kMs);
  EXPECT_EQ(node->stats().stale_episodes, 2u);
}

TEST_F(SpyNode, NoStateAtAllIsStaleAfterTheTimeout) {
  ControllerNodeConfig c;
  c.state_timeout_s = 0.05;
  make(c);
  node->step(0);
  node->step(40 * kMs);
  EXPECT_FALSE(node->stale());
  node->step(60 * kMs);
  EXPECT_TRUE(node->stale());
  EXPECT_EQ(node->health(), Health::kDegraded);
}

msg::AllocationStatus allocation(std::uint8_t roll, std::uint8_t pitch, std::uint8_t yaw, std::uint8_t thrust) {
  msg::AllocationStatus a;
  a.limit({roll, pitch, yaw, thrust});
  return a;
}

TEST_F(SpyNode, PerAxisAllocationStatusReachesTheCoreAndExpires) {
  ControllerNodeConfig c;
  c.state_timeout_s = 0.05;
  make(c);
  constexpr std::uint8_t F = msg::ALLOC_FREE, U = msg::ALLOC_UPPER, L = msg::ALLOC_LOWER;
  bus.inject(topics::kAllocation, allocation(F, F, L, F));  // yaw only
  feed(0, 4 * kMs);
  EXPECT_TRUE(calls.back().sat.yaw);
  EXPECT_FALSE(calls.back().sat.roll_pitch);
  EXPECT_FALSE(calls.back().sat.thrust);
  EXPECT_TRUE(bus.last_published(topics::kControlStatus)->saturated());
  bus.inject(topics::kAllocation, allocation(F, U, F, F));  // pitch -> roll_pitch
  feed(4 * kMs, 8 * kMs);
  EXPECT_TRUE(calls.back().sat.roll_pitch);
  EXPECT_FALSE(calls.back().sat.yaw);
  bus.inject(topics::kAllocation, allocation(F, F, F, U));  // thrust
  feed(8 * kMs, 12 * kMs);
  EXPECT_TRUE(calls.back().sat.thrust);
  EXPECT_FALSE(calls.back().sat.roll_pitch);
  bus.inject(topics::kAllocation, allocation(F, F, F, F));
  feed(12 * kMs, 16 * kMs);
  EXPECT_FALSE(calls.back().sat.any());
  EXPECT_FALSE(bus.last_published(topics::kControlStatus)->saturated());
  bus.inject(topics::kAllocation, allocation(L, F, F, F));
  feed(16 * kMs, 20 * kMs);
  EXPECT_TRUE(calls.back().sat.roll_pitch);
  feed(100 * kMs, 100 * kMs);  // the report is 84 ms old: no longer trusted
  EXPECT_FALSE(calls.back().sat.any());
}

TEST_F(SpyNode, AllocationStatusIgnoredWhenSwitchedOff) {
  ControllerNodeConfig c;
  c.use_allocation_status = false;
  make(c);
  bus.inject(topics::kAllocation, allocation(msg::ALLOC_UPPER, msg::ALLOC_UPPER, msg::ALLOC_UPPER, msg::ALLOC_UPPER));
  feed(0, 4 * kMs);
  EXPECT_FALSE(calls.back().sat.any());
}

// ---- rogue publisher on vehicle/state (issue 11) -------------------------------------------

/// A swinging hover, 250 Hz, sample k stamped at 1 s + 4k ms.
msg::VehicleState swinging(int k) {
  const std::uint64_t ts = 1'000 * kMs + static_cast<std::uint64_t>(k) * 4 * kMs;
  msg::VehicleState s = state(ts, Vector3d(0.01 * std::sin(0.02 * k), 0.0, 1.0 - 0.001 * std::cos(0.03 * k)));
  auto q = s.q();
  auto qd = s.qd();
  q[6] = 0.2 * std::sin(0.017 * k);
  qd[6] = 0.2 * 0.017 * 250.0 * std::cos(0.017 * k);
  s.q(q);
  s.qd(qd);
  return s;
}

/// Runs `n` swinging samples through a real anti_swing node; before sample `at`, `rogue` is
/// delivered in a tick of its own (node time = the previous sample's + 2 ms). Returns every
/// wrench and status published.
struct Run {
  std::vector<msg::ControlWrench> wrenches;
  std::vector<msg::ControllerStatus> statuses;
  ControllerNodeStats stats;
};
Run run_with(int n, int at, const std::optional<msg::VehicleState>& rogue) {
  bus::FakeBus bus;
  ControllerNode node(bus, ControllerNodeConfig{}, anti_swing_gains());
  for (int k = 0; k < n; ++k) {
    const msg::VehicleState s = swinging(k);
    if (k == at && rogue) {
      bus.inject(topics::kVehicleState, *rogue);
      node.step(static_cast<std::int64_t>(s.timestamp_sample()) - 2 * kMs);
    }
    bus.inject(topics::kVehicleState, s);
    node.step(static_cast<std::int64_t>(s.timestamp_sample()) + 1 * kMs);
  }
  return {bus.published(topics::kControlWrench), bus.published(topics::kControlStatus), node.stats()};
}

void expect_all_finite(const Run& r) {
  for (const auto& w : r.wrenches) {
    EXPECT_TRUE(std::isfinite(w.u1()));
    for (double t : w.tau_B()) EXPECT_TRUE(std::isfinite(t));
  }
  for (const auto& s : r.statuses) {
    EXPECT_TRUE(std::isfinite(s.rho()) && std::isfinite(s.gamma()) && std::isfinite(s.r_norm()) &&
                std::isfinite(s.xi_norm()) && std::isfinite(s.cable_length()));
    for (double k : s.kappa_hat()) EXPECT_TRUE(std::isfinite(k));
  }
}

/// The rogue sample is rejected and changes nothing: every wrench after it is bit for bit the
/// one of the run without it (the adaptation never saw it, dt was not poisoned).
void expect_harmless(const msg::VehicleState& rogue, const char* what) {
  SCOPED_TRACE(what);
  constexpr int kN = 300, kAt = 150;
  const Run ref = run_with(kN, kAt, std::nullopt);
  const Run got = run_with(kN, kAt, rogue);
  expect_all_finite(got);
  EXPECT_EQ(got.stats.rejected_states, 1u);
  ASSERT_EQ(got.wrenches.size(), ref.wrenches.size()) << "no wrench lost, none added";
  for (std::size_t i = 0; i < ref.wrenches.size(); ++i) {
    EXPECT_EQ(got.wrenches[i].u1(), ref.wrenches[i].u1()) << i;
    EXPECT_EQ(got.wrenches[i].tau_B(), ref.wrenches[i].tau_B()) << i;
    EXPECT_EQ(got.wrenches[i].timestamp_sample(), ref.wrenches[i].timestamp_sample()) << i;
  }
  ASSERT_FALSE(got.statuses.empty());
  EXPECT_EQ(got.statuses.back().kappa_hat(), ref.statuses.back().kappa_hat()) << "kappa_hat not pinned";
  EXPECT_EQ(got.statuses.back().rejected_inputs(), 1u);
}

msg::VehicleState rogue_q(int i, double v) {
  msg::VehicleState s = swinging(150);
  s.timestamp_sample(s.timestamp_sample() - 3 * kMs);  // between samples 149 and 150
  auto q = s.q();
  q[static_cast<std::size_t>(i)] = v;
  s.q(q);
  return s;
}

TEST(RoguePublisher, HugeFiniteValuesAreRejectedAndNeverMakeANonFiniteOutput) {
  expect_harmless(rogue_q(0, 1e300), "1e300 in x");
  expect_harmless(rogue_q(2, std::numeric_limits<double>::max()), "DBL_MAX in z");
  expect_harmless(rogue_q(6, 1e154), "1e154 in alpha_x");
}

TEST(RoguePublisher, AMegametreGlitchDoesNotPinKappaHat) { expect_harmless(rogue_q(1, 1e6), "1e6 m in y"); }

TEST(RoguePublisher, FutureStampsAreRejectedWithoutBlockingTheController) {
  msg::VehicleState s = swinging(150);
  const std::uint64_t ts = s.timestamp_sample();
  s.timestamp_sample(ts + 1'000 * kMs);
  expect_harmless(s, "1 s ahead");
  s.timestamp_sample(ts + 3'600'000 * kMs);
  expect_harmless(s, "an hour ahead");
  s.timestamp_sample(std::numeric_limits<std::uint64_t>::max());
  expect_harmless(s, "UINT64_MAX");
}

TEST(RoguePublisher, OldStampIsRejected) {
  msg::VehicleState s = swinging(150);
  s.timestamp_sample(1'000);  // ~1.6 s behind the node clock
  expect_harmless(s, "1.6 s old");
}

/// A core whose output can be made absurd.
class WildController final : public control::Controller {
 public:
  double u1 = 10.0;
  double kappa = 0.0;
  int resets = 0;
  std::optional<Wrench> update(const State8&, const Setpoint&, double, const control::SaturationFeedback&) override {
    Wrench w;
    w.u1 = u1;
    return w;
  }
  void reset() override { ++resets; }
  [[nodiscard]] control::ControllerStatus status() const override {
    control::ControllerStatus s;
    s.kappa_hat = {kappa, 0.0, 0.0};
    return s;
  }
  [[nodiscard]] std::string name() const override { return "wild"; }
};

TEST(ControllerOutputs, AbsurdWrenchOrNonFiniteStatusIsNeverPublishedAndResetsTheCore) {
  bus::FakeBus bus;
  auto core = std::make_unique<WildController>();
  WildController* wild = core.get();
  ControllerNode node(bus, ControllerNodeConfig{}, std::move(core));
  bus.inject(topics::kMixerStatus, mixer(msg::MIXER_ARMED));
  bus.inject(topics::kVehicleState, state(4 * kMs));
  node.step(4 * kMs);
  ASSERT_EQ(bus.published(topics::kControlWrench).size(), 1u);
  for (double bad : {1e300, std::numeric_limits<double>::infinity(), kNaN, -500.0}) {
    wild->u1 = bad;
    bus.clear_history();
    bus.inject(topics::kVehicleState, state(static_cast<std::uint64_t>(node.stats().states_received + 1) * 4 * kMs));
    node.step(static_cast<std::int64_t>(node.stats().states_received + 1) * 4 * kMs);
    EXPECT_TRUE(bus.published(topics::kControlWrench).empty()) << bad;
  }
  EXPECT_EQ(node.stats().rejected_outputs, 4u);
  EXPECT_EQ(wild->resets, 4);
  wild->u1 = 10.0;
  wild->kappa = kNaN;  // the wrench is fine, the status is not
  bus.clear_history();
  bus.inject(topics::kVehicleState, state(100 * kMs));
  node.step(100 * kMs);
  EXPECT_TRUE(bus.published(topics::kControlWrench).empty());
  EXPECT_TRUE(bus.published(topics::kControlStatus).empty());
  EXPECT_EQ(node.stats().rejected_outputs, 5u);
}

TEST(ControllerStatusMsg, CarriesTheModeTheStaleFlagAndTheLongestSettingName) {
  bus::FakeBus bus;
  ControllerNodeConfig cfg;
  cfg.controller = "anti_swing_no_gamma";
  control::ControllerConfig gains = anti_swing_gains();
  ControllerNode node(bus, cfg, gains);
  bus.inject(topics::kVehicleState, state(4 * kMs));
  node.step(4 * kMs);
  auto st = *bus.last_published(topics::kControlStatus);
  EXPECT_EQ(st.mode(), msg::CONTROLLER_TRACK);
  EXPECT_FALSE(st.stale());
  EXPECT_EQ(bus::get_text(st.controller_id()), "anti_swing_no_gamma");
  EXPECT_EQ(bus::get_text(bus.last_published(topics::kControlWrench)->controller_id()), "anti_swing_no_gamma");
  for (const auto& name : controller_names()) EXPECT_LT(name.size(), st.controller_id().size()) << name;
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_FAILSAFE));
  bus.inject(topics::kVehicleState, state(8 * kMs));
  node.step(8 * kMs);
  EXPECT_EQ(bus.last_published(topics::kControlStatus)->mode(), msg::CONTROLLER_FAILSAFE);
  node.step(200 * kMs);  // stale
  st = *bus.last_published(topics::kControlStatus);
  EXPECT_TRUE(st.stale());
  bus.inject(topics::kSafetyStatus, safety(msg::SAFETY_KILL));
  bus.inject(topics::kVehicleState, state(204 * kMs));
  node.step(204 * kMs);
  bus.inject(topics::kVehicleState, state(200 * kMs));  // out of order: a status with the mode
  node.step(208 * kMs);
  EXPECT_EQ(bus.last_published(topics::kControlStatus)->mode(), msg::CONTROLLER_KILL);
}

// ---- config ------------------------------------------------------------------------------

class NodeConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("antiswing_ctlnode_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "sub");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(NodeConfig, ShippedConfigLoadsAndItsGainsResolve) {
  const fs::path node_file = fs::path(ANTISWING_SOURCE_DIR) / "config/controller_node.yaml";
  const auto cfg = config::load_file<ControllerNodeConfig>(node_file);
  EXPECT_EQ(cfg.rate_hz, 250.0);
  EXPECT_EQ(cfg.failsafe_descent_rate, 0.3);
  const std::string f = resolve_controller_file(cfg.controller_file, node_file.string(), ANTISWING_SOURCE_DIR);
  EXPECT_TRUE(fs::equivalent(f, fs::path(ANTISWING_SOURCE_DIR) / "config/controller/anti_swing.yaml"));
  EXPECT_EQ(load_gains(cfg, f).type, control::ControllerType::kAntiSwing);
}

TEST_F(NodeConfig, EverySettingNameLoadsItsShippedGains) {
  for (const auto& name : controller_names()) {
    ControllerNodeConfig cfg;
    cfg.controller = name;
    const std::string f = resolve_controller_file("config/controller/" + name + ".yaml", "", ANTISWING_SOURCE_DIR);
    EXPECT_NO_THROW(load_gains(cfg, f)) << name;
  }
}

TEST_F(NodeConfig, RelativeToTheNodeFileFirstThenTheRoot) {
  std::ofstream(dir_ / "sub" / "g.yaml") << "type: pid\n";
  std::ofstream(dir_ / "g.yaml") << "type: anti_swing\n";
  const std::string node_file = (dir_ / "sub" / "node.yaml").string();
  EXPECT_TRUE(fs::equivalent(resolve_controller_file("g.yaml", node_file, dir_.string()), dir_ / "sub" / "g.yaml"));
  fs::remove(dir_ / "sub" / "g.yaml");
  EXPECT_TRUE(fs::equivalent(resolve_controller_file("g.yaml", node_file, dir_.string()), dir_ / "g.yaml"));
  const std::string abs = (dir_ / "g.yaml").string();
  EXPECT_EQ(resolve_controller_file(abs, "", ""), abs);
}

TEST_F(NodeConfig, MissingGainsFileIsOneLineNamingTheKey) {
  try {
    resolve_controller_file("nope.yaml", (dir_ / "node.yaml").string(), dir_.string());
    FAIL() << "no throw";
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("key 'controller_file'"), std::string::npos) << m;
    EXPECT_NE(m.find("value 'nope.yaml'"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

TEST_F(NodeConfig, GainsOfAnotherLawAreRefused) {
  ControllerNodeConfig cfg;
  cfg.controller = "pid";
  const std::string f = (fs::path(ANTISWING_SOURCE_DIR) / "config/controller/anti_swing.yaml").string();
  try {
    load_gains(cfg, f);
    FAIL() << "no throw";
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("key 'type'"), std::string::npos) << m;
    EXPECT_NE(m.find("expected 'pid'"), std::string::npos) << m;
  }
  EXPECT_EQ(law_of("anti_swing_no_gamma"), control::ControllerType::kAntiSwing);
  EXPECT_EQ(law_of("adaptive_baseline"), control::ControllerType::kAdaptiveBaseline);
  EXPECT_THROW((void)law_of("anti_swing_foo"), std::invalid_argument);  // no prefix rule: the table
}

TEST_F(NodeConfig, OutOfRangeAndUnknownNamesAreRefused) {
  std::ofstream(dir_ / "bad.yaml") << "failsafe_descent_rate: 5\n";
  EXPECT_THROW(config::load_file<ControllerNodeConfig>(dir_ / "bad.yaml"), config::ConfigError);
  std::ofstream(dir_ / "name.yaml") << "controller: lqr\n";
  EXPECT_THROW(config::load_file<ControllerNodeConfig>(dir_ / "name.yaml"), config::ConfigError);
}

TEST_F(NodeConfig, DocsCarryTheCurrentKeyTable) {
  std::ostringstream table;
  config::write_markdown<ControllerNodeConfig>(table);
  std::ifstream in(fs::path(ANTISWING_SOURCE_DIR) / "docs/controller_node.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(doc.find(table.str()), std::string::npos)
      << "docs/controller_node.md lacks the key table of write_markdown<ControllerNodeConfig>:\n"
      << table.str();
}

}  // namespace
}  // namespace antiswing::controller_node
