#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/simulator/scenario.hpp"
#include "antiswing/simulator/simulation.hpp"
#include "antiswing/simulator/vehicle_params.hpp"
#include "test_paths.hpp"

namespace antiswing::sim {
namespace {

using testing::repo_file;

const char* const kScenarios[] = {"hover_push_wind", "clasp", "unclasp", "gusts", "tune_push"};

TEST(ScenarioFiles, VehicleFileLoadsAndPassesCheck) {
  const auto p = config::load_file<VehicleParams>(repo_file("config/vehicle/q450.yaml"));
  EXPECT_NO_THROW(p.check());
  EXPECT_DOUBLE_EQ(p.mass_vehicle, 1.5);
  EXPECT_DOUBLE_EQ(p.mass_payload, 0.2);
  EXPECT_DOUBLE_EQ(p.cable_length, 0.6);
  // Angles in degrees in the file, radians in the geometry.
  EXPECT_NEAR(p.rotor_geometry().angle[1], 135.0 * 3.14159265358979323846 / 180.0, 1e-15);
  // Hover needs about 2/3 of the maximum rotor speed: a sane thrust margin.
  const double w = hover_rotor_speeds(p, true)[0];
  EXPECT_GT(w, 0.5 * p.omega_max);
  EXPECT_LT(w, 0.8 * p.omega_max);
}

TEST(ScenarioFiles, EveryScenarioLoadsChecksAndRuns) {
  for (const char* name : kScenarios) {
    SCOPED_TRACE(name);
    const auto s = config::load_file<Scenario>(repo_file(std::string("config/scenarios/") + name + ".yaml"));
    EXPECT_EQ(s.name, name);
    EXPECT_NO_THROW(s.check());
    ASSERT_TRUE(std::filesystem::exists(repo_file(s.vehicle))) << s.vehicle;
    const auto p = config::load_file<VehicleParams>(repo_file(s.vehicle));
    Simulation sim(p, s, s.seed);
    const Vector4d w = hover_rotor_speeds(p, s.payload_attached);
    for (int k = 0; k < 100; ++k) sim.step(w);
    EXPECT_TRUE(sim.truth().q.allFinite());
  }
}

TEST(ScenarioFiles, HoverPushWindIsTheThesisExperiment) {
  const auto s = config::load_file<Scenario>(repo_file("config/scenarios/hover_push_wind.yaml"));
  EXPECT_TRUE(s.evaluation);
  EXPECT_DOUBLE_EQ(s.duration, 20.0);
  EXPECT_DOUBLE_EQ(s.sim_rate_hz, 1000.0);
  EXPECT_EQ(s.target().p_WB, Vector3d(0.0, 0.0, 1.0));
  EXPECT_EQ(s.initial_state().q.head<3>(), Vector3d(0.0, 0.0, 1.0));
  bool push_at_2 = false, wind = false;
  for (const auto& e : s.events) {
    push_at_2 |= (e.kind == EventKind::kPush && e.t == 2.0);
    wind |= (e.kind == EventKind::kWind);
  }
  EXPECT_TRUE(push_at_2);
  EXPECT_TRUE(wind);
}

TEST(ScenarioFiles, TuningScenarioIsMarkedAndDiffersFromEvaluation) {
  const auto tune = config::load_file<Scenario>(repo_file("config/scenarios/tune_push.yaml"));
  const auto eval = config::load_file<Scenario>(repo_file("config/scenarios/hover_push_wind.yaml"));
  EXPECT_FALSE(tune.evaluation);
  EXPECT_NE(tune.seed, eval.seed);
  auto first_push = [](const Scenario& s) {
    for (const auto& e : s.events)
      if (e.kind == EventKind::kPush) return e;
    return TimelineEvent{};
  };
  EXPECT_NE(first_push(tune).t, first_push(eval).t);
  EXPECT_NE(first_push(tune).force, first_push(eval).force);
}

TEST(ScenarioFiles, BadScenarioStopsWithOneLine) {
  const auto dir = std::filesystem::temp_directory_path() / "antiswing_scenario_test";
  std::filesystem::create_directories(dir);
  const auto f = dir / "bad.yaml";
  std::ofstream(f) << "name: x\nevents:\n  - {kind: shove, t: 1.0}\n";
  try {
    (void)config::load_file<Scenario>(f);
    FAIL() << "accepted";
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("events[0].kind"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

/// The ConfigError of loading `text` as T ("" if it loads).
template <class T>
std::string load_error(const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("antiswing_scenario_rules_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  const auto f = dir / "f.yaml";
  std::ofstream(f) << text;
  std::string msg;
  try {
    (void)config::load_file<T>(f);
  } catch (const config::ConfigError& e) {
    msg = e.what();
  }
  std::filesystem::remove_all(dir);
  return msg.empty() ? msg : msg.substr(msg.find(": key") + 2);
}

TEST(ScenarioFiles, EveryVehicleRuleIsAStandardConfigError) {
  EXPECT_EQ(load_error<VehicleParams>("rotor_spin: [1, 0.5, -1, 1]\n"),
            "key 'rotor_spin[1]': value '0.5': expected one of {-1, 1}");
  EXPECT_EQ(load_error<VehicleParams>("rotor_spin: [1, 0, -1, 1]\n"),
            "key 'rotor_spin[1]': value '0': expected one of {-1, 1}");
  EXPECT_EQ(load_error<VehicleParams>("omega_min: 900\nomega_max: 800\n"),
            "key 'omega_min': value '900': expected >= 0 and < omega_max (800)");
  EXPECT_EQ(load_error<VehicleParams>("rotor_angle_deg: [45, 45, 45, 45]\n").rfind("key 'rotor_angle_deg'", 0), 0u);
  EXPECT_EQ(load_error<VehicleParams>("mass_vehicle: 2\n"), "");
}

TEST(ScenarioFiles, EveryScenarioRuleIsAStandardConfigError) {
  EXPECT_EQ(load_error<Scenario>("sim_rate_hz: 400\n"),
            "key 'sensors.imu.rate_hz': value '500': expected at most sim_rate_hz (400 Hz)");
}

}  // namespace
}  // namespace antiswing::sim
