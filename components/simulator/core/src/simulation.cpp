#include "antiswing/simulator/simulation.hpp"

#include <cmath>

namespace antiswing::sim {
namespace {
// Stream numbers for derive_seed: one independent generator per random source.
constexpr std::uint64_t kStreamWind = 1;
constexpr std::uint64_t kStreamMocap = 2;
constexpr std::uint64_t kStreamImu = 3;
constexpr std::uint64_t kStreamSwing = 4;

const Scenario& checked(const Scenario& s) {
  s.check();
  return s;
}
}  // namespace

Simulation::Simulation(const VehicleParams& params, const Scenario& scenario, std::uint64_t seed)
    : params_(params),
      scenario_(checked(scenario)),
      seed_(seed),
      dt_(1.0 / scenario.sim_rate_hz),
      total_steps_(static_cast<std::uint64_t>(std::llround(scenario.duration * scenario.sim_rate_hz))),
      plant_(params),
      timeline_(scenario.events, derive_seed(seed, kStreamWind)),
      mocap_model_(scenario.sensors.mocap, derive_seed(seed, kStreamMocap)),
      imu_model_(scenario.sensors.imu, derive_seed(seed, kStreamImu)),
      swing_model_(scenario.sensors.swing, derive_seed(seed, kStreamSwing)) {
  reset();
}

void Simulation::reset() {
  time_ = 0.0;
  step_count_ = 0;
  held_steps_ = 0;
  timeline_ = DisturbanceTimeline(scenario_.events, derive_seed(seed_, kStreamWind));
  mocap_model_ = MocapModel(scenario_.sensors.mocap, derive_seed(seed_, kStreamMocap));
  imu_model_ = ImuModel(scenario_.sensors.imu, derive_seed(seed_, kStreamImu));
  swing_model_ = SwingSensorModel(scenario_.sensors.swing, derive_seed(seed_, kStreamSwing));
  plant_.set_payload_attached(scenario_.payload_attached);
  plant_.reset(scenario_.initial_state());
  report_ = StepReport{};
  disturbance_ = Disturbance{};
  mocap_.reset();
  imu_.reset();
  swing_.reset();
  commands_.clear();
  applied_cmd_ = plant_.rotor_speeds();
}

void Simulation::step(const Vector4d& omega_cmd) {
  const double t_scenario = scenario_time();
  for (const auto& e : timeline_.take_switch_events(t_scenario))
    plant_.set_payload_attached(e.kind == EventKind::kClasp);
  disturbance_ = timeline_.sample(t_scenario, dt_);
  if (scenario_.command_latency > 0.0) {
    commands_.emplace_back(time_, omega_cmd);
    while (!commands_.empty() && commands_.front().first + scenario_.command_latency <= time_ + 1e-9) {
      applied_cmd_ = commands_.front().second;
      commands_.pop_front();
    }
  } else {
    applied_cmd_ = omega_cmd;
  }
  report_ = plant_.step(dt_, applied_cmd_, disturbance_);
  ++step_count_;
  update_sensors(plant_.acceleration());
}

void Simulation::step_held() {
  ++held_steps_;
  report_ = StepReport{};
  disturbance_ = Disturbance{};
  update_sensors(Vector8d::Zero());
}

void Simulation::update_sensors(const Vector8d& qdd) {
  time_ = static_cast<double>(step_count_ + held_steps_) * dt_;
  SensorTruth truth;
  truth.t = time_;
  truth.state = plant_.state();
  truth.qdd = qdd;
  truth.payload_attached = plant_.payload_attached();
  mocap_ = mocap_model_.update(truth);
  imu_ = imu_model_.update(truth);
  swing_ = swing_model_.update(truth);
}

}  // namespace antiswing::sim
