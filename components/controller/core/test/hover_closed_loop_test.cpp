// Functional tests: the shipped controller settings (config/controller/*.yaml) in closed loop
// with the simulator core (8-DoF plant, rotor lag, wind) and the mixer core, 60 s each:
// hover without a payload, and hover after an unclasp while the payload swings. The
// controller sees the true state one control period late (the loop delay of the graph).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include <gtest/gtest.h>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/control/factory.hpp"
#include "antiswing/mixer/mixer.hpp"
#include "antiswing/simulator/simulation.hpp"

namespace antiswing::control {
namespace {

std::filesystem::path repo_file(const std::string& relative) {
  return std::filesystem::path(ANTISWING_SOURCE_DIR) / relative;
}

struct HoverResult {
  bool diverged = false;
  double max_pos_err_late = 0.0;   // m, over the last 30 s
  double max_kappa = 0.0;          // max kappa_hat_i over the run
  double kappa_end = 0.0;          // max kappa_hat_i at the end
  double kappa_mid = 0.0;          // at t = 30 s
  double gravity_end = 0.0;        // N
  double max_tilt_deg_late = 0.0;  // deg, last 30 s
  double mean_z_err_late = 0.0;    // m, mean z - z_set over the last 30 s (the gravity offset)
  double cable_length_end = 0.0;   // m, the anti-swing status's cable length at the end
};

using Edit = std::function<void(ControllerConfig&, sim::VehicleParams&)>;

HoverResult fly(const std::string& setting, const sim::Scenario& sc, std::uint64_t seed, const Edit& edit = {}) {
  auto vehicle = config::load_file<sim::VehicleParams>(repo_file(sc.vehicle));
  auto cfg = config::load_file<ControllerConfig>(repo_file("config/controller/" + setting + ".yaml"));
  if (edit) edit(cfg, vehicle);
  sim::Simulation simulation(vehicle, sc, seed);
  auto ctrl = make_controller(setting, cfg);
  mixer::MixerParams mp;
  mp.geometry = vehicle.rotor_geometry();
  mp.omega_min = vehicle.omega_min;
  mp.omega_max = vehicle.omega_max;
  mixer::Mixer mix(mp);
  const double dt_c = 1.0 / cfg.rate_hz;
  const auto every = static_cast<int>(std::lround(dt_c / simulation.dt()));
  Vector4d omega = sim::hover_rotor_speeds(vehicle, sc.payload_attached);
  State8 late = simulation.truth();  // one control period old
  SaturationFeedback sat;
  HoverResult r;
  double z_sum = 0.0;
  int z_n = 0;
  for (int k = 0; !simulation.done(); ++k) {
    if (k % every == 0) {
      if (const auto w = ctrl->update(late, sc.target(), dt_c, sat)) {
        const auto& a = mix.allocate(*w);
        omega = a.omega;
        sat.thrust = a.saturation.thrust_changed;
        sat.roll_pitch = a.saturation.roll_pitch_reduced;
        sat.yaw = a.saturation.yaw_reduced;
      }
      late = simulation.truth();
      const auto st = ctrl->status();
      const double km = *std::max_element(st.kappa_hat.begin(), st.kappa_hat.end());
      r.max_kappa = std::max(r.max_kappa, km);
      r.kappa_end = km;
      if (std::abs(simulation.time() - 30.0) < 0.5 * dt_c) r.kappa_mid = km;
      r.gravity_end = st.gravity_estimate;
      r.cable_length_end = st.cable_length;
    }
    simulation.step(omega);
    const State8& x = simulation.truth();
    if (!x.q.allFinite() || std::abs(x.q(idx::kPhi)) > 1.5 || std::abs(x.q(idx::kTheta)) > 1.5 || x.q(idx::kZ) < 0.0) {
      r.diverged = true;
      break;
    }
    if (simulation.time() > sc.duration - 30.0) {
      r.max_pos_err_late = std::max(r.max_pos_err_late, (x.q.head<3>() - sc.target().p_WB).norm());
      z_sum += x.q(idx::kZ) - sc.target().p_WB.z();
      ++z_n;
      r.max_tilt_deg_late =
          std::max(r.max_tilt_deg_late, 57.3 * std::max(std::abs(x.q(idx::kPhi)), std::abs(x.q(idx::kTheta))));
    }
  }
  if (z_n > 0) r.mean_z_err_late = z_sum / z_n;
  return r;
}

sim::Scenario base(bool payload) {
  sim::Scenario sc;
  sc.name = "hover_test";
  sc.duration = 60.0;
  sc.payload_attached = payload;
  sim::TimelineEvent wind;
  wind.kind = sim::EventKind::kWind;
  wind.wind = {0.0, 2.0, 0.0};
  wind.turbulence_std = 0.3;
  sc.events.push_back(wind);
  return sc;
}

// Every shipped setting holds the position within 15 cm over the last 30 s. The linear ablation
// keeps the nominal 1.7 kg gravity term without adaptation, so without the payload it hangs
// above the set-point by about (1.7 - m) g / K_z (K_z the z row's stiffness); the test below
// checks that the adaptation of the gravity term (2.20e) removes most of that offset: the mean
// height error over the last 30 s (the lateral error in the wind is the same for both and is not
// what the gravity term acts on).
void check_position(const std::string& setting, const HoverResult& r) {
  EXPECT_LT(r.max_pos_err_late, 0.15) << setting;
}

TEST(HoverWithoutPayload, TheAdaptiveGravityTermRemovesTheLinearAblationsOffset) {
  for (std::uint64_t seed : {1u, 2u}) {
    const HoverResult adaptive = fly("anti_swing", base(false), seed);
    const HoverResult linear = fly("anti_swing_linear", base(false), seed);
    ASSERT_FALSE(adaptive.diverged || linear.diverged) << seed;
    EXPECT_GT(linear.mean_z_err_late, 0.02) << "seed " << seed << ": the linear ablation hangs above the set-point";
    EXPECT_LT(std::abs(adaptive.mean_z_err_late), 0.3 * linear.mean_z_err_late)
        << "seed " << seed << ": anti_swing " << adaptive.mean_z_err_late << " m, anti_swing_linear "
        << linear.mean_z_err_late << " m";
  }
}

class HoverSixtySeconds : public ::testing::TestWithParam<std::string> {};

TEST_P(HoverSixtySeconds, WithoutPayloadGainsStayBoundedAndPositionHeld) {
  for (std::uint64_t seed : {1u, 2u}) {
    const HoverResult r = fly(GetParam(), base(false), seed);
    ASSERT_FALSE(r.diverged) << GetParam() << " seed " << seed;
    EXPECT_LT(r.max_tilt_deg_late, 10.0) << GetParam();
    EXPECT_LE(r.max_kappa, 5.0) << GetParam();  // kappa_max of the shipped file (projection)
    check_position(GetParam(), r);
    // No drift: the gains at the end are not above the gains at half time (+ noise).
    EXPECT_LE(r.kappa_end, r.kappa_mid * 1.5 + 0.05) << GetParam();
  }
}

TEST_P(HoverSixtySeconds, AfterUnclaspWhileSwingingGainsStayBoundedAndPositionHeld) {
  for (std::uint64_t seed : {1u, 2u}) {
    sim::Scenario sc = base(true);
    sim::TimelineEvent push;
    push.kind = sim::EventKind::kPush;
    push.t = 1.0;
    push.duration = 0.2;
    push.force = {2.0, -1.0, 0.0};  // 0.45 N s: about twice the thesis's push
    sc.events.push_back(push);
    sim::TimelineEvent unclasp;
    unclasp.kind = sim::EventKind::kUnclasp;
    unclasp.t = 1.8 + 0.1 * static_cast<double>(seed);  // mid-swing
    sc.events.push_back(unclasp);
    const HoverResult r = fly(GetParam(), sc, seed);
    ASSERT_FALSE(r.diverged) << GetParam() << " seed " << seed;
    EXPECT_LT(r.max_tilt_deg_late, 10.0) << GetParam();
    EXPECT_LE(r.max_kappa, 5.0) << GetParam();  // kappa_max of the shipped file (projection)
    check_position(GetParam(), r);
    EXPECT_LE(r.kappa_end, r.kappa_mid * 1.5 + 0.05) << GetParam();
    if (GetParam() == "anti_swing" || GetParam() == "adaptive_baseline") {
      // The gravity term adapted down toward the vehicle alone (1.5 kg), away from 1.7 kg.
      EXPECT_LT(r.gravity_end, 1.62 * 9.80665) << GetParam();
    }
  }
}

// The cable-length estimate of the swing schedule (2.6''') in closed loop with the plant: the
// shipped anti_swing (its schedule and estimate as shipped), one push on a 0.3 m and on a 1.2 m
// cable (the estimate starts at the nominal 0.6 m), and the estimate ends within 10 % of the truth.
TEST(CableEstimateInClosedLoop, APushRevealsTheCableLength) {
  for (double L : {0.3, 1.2}) {
    sim::Scenario sc = base(true);
    sc.duration = 12.0;
    sim::TimelineEvent push;
    push.kind = sim::EventKind::kPush;
    push.t = 1.0;
    push.duration = 0.2;
    push.force = {1.5, 0.5, 0.0};
    sc.events.push_back(push);
    const HoverResult r = fly("anti_swing", sc, 1, [L](ControllerConfig& c, sim::VehicleParams& v) {
      ASSERT_FALSE(c.anti_swing.swing_schedule.cable.empty());
      v.cable_length = L;
    });
    ASSERT_FALSE(r.diverged) << L;
    EXPECT_NEAR(r.cable_length_end, L, 0.1 * L) << "L " << L;
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedSettings, HoverSixtySeconds,
                         ::testing::Values("anti_swing", "anti_swing_linear", "adaptive_baseline", "lqr"));

}  // namespace
}  // namespace antiswing::control
