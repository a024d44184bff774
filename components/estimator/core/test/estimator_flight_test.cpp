// The estimator on simulated flights (docs/estimator.md, "Accuracy"): the simulator core's
// hover_push_wind scenario flown by the pid controller of the controller core on the TRUE
// state, while the estimator runs on the modelled sensor samples (noise, bias, latency,
// dropouts, ADC quantisation). RMS errors against ground truth at the current time are
// checked against stated bounds and against finite differencing of the raw measurements.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/control/factory.hpp"
#include "antiswing/estimator/estimator.hpp"
#include "antiswing/math/rotation.hpp"
#include "antiswing/mixer/mixer.hpp"
#include "antiswing/simulator/simulation.hpp"

namespace antiswing::estimator {
namespace {

const std::filesystem::path kRoot = ANTISWING_SOURCE_DIR;

std::int64_t ns(double t) { return static_cast<std::int64_t>(std::llround(t * 1e9)); }

/// RMS accumulators of one state source, per group (norm over the group's axes).
struct Errors {
  double pos = 0, vel = 0, att = 0, att_rate = 0, swing = 0, swing_rate = 0;
  int n = 0;
  void add(const State8& e, const State8& truth) {
    const Vector8d dq = e.q - truth.q, dqd = e.qd - truth.qd;
    pos += dq.head<3>().squaredNorm();
    vel += dqd.head<3>().squaredNorm();
    att += dq.segment<3>(3).squaredNorm();
    att_rate += dqd.segment<3>(3).squaredNorm();
    swing += dq.tail<2>().squaredNorm();
    swing_rate += dqd.tail<2>().squaredNorm();
    ++n;
  }
  struct Rms {
    double pos, vel, att_deg, att_rate_deg, swing_deg, swing_rate_deg;
  };
  Rms rms() const {
    const double k = 1.0 / n;
    return {std::sqrt(pos * k),
            std::sqrt(vel * k),
            std::sqrt(att * k) * math::kRadToDeg,
            std::sqrt(att_rate * k) * math::kRadToDeg,
            std::sqrt(swing * k) * math::kRadToDeg,
            std::sqrt(swing_rate * k) * math::kRadToDeg};
  }
};

/// The raw measurements, held and finite-differenced: what a controller would get without an estimator.
struct FiniteDifference {
  bool have_pose = false, have_swing = false;
  double t_pose = 0, t_swing = 0;
  Vector3d p = Vector3d::Zero(), v = Vector3d::Zero(), eta = Vector3d::Zero(), eta_d = Vector3d::Zero();
  Matrix3d R = Matrix3d::Identity();
  Vector2d alpha = Vector2d::Zero(), alpha_d = Vector2d::Zero();
  void pose(const sim::MocapSample& m) {
    const Vector3d eta_new = euler_zyx(m.q_WB.toRotationMatrix());
    if (have_pose) {
      const double dt = m.t_sample - t_pose;
      v = (m.p_WB - p) / dt;
      eta_d = (eta_new - eta) / dt;
    }
    p = m.p_WB;
    eta = eta_new;
    R = m.q_WB.toRotationMatrix();
    t_pose = m.t_sample;
    have_pose = true;
  }
  void swing(const sim::SwingSample& s) {
    const Vector2d a = swing_body_to_world(s.angle_B, R);
    if (have_swing) alpha_d = (a - alpha) / (s.t_sample - t_swing);
    alpha = a;
    t_swing = s.t_sample;
    have_swing = true;
  }
  State8 state() const {
    State8 x;
    x.q << p, eta, alpha;
    x.qd << v, eta_d, alpha_d;
    return x;
  }
};

struct FlightResult {
  Errors::Rms est, fd;
  EstimatorStats stats;
  std::vector<double> t;                // s, control ticks
  std::vector<bool> pose_valid, valid;  // at each tick
  std::vector<double> pos_err;          // m, at each tick
  std::vector<double> pos_std;          // m, largest 1-sigma of p_WB at each tick
};

struct FlightOptions {
  double duration = 8.0;                    // s
  double mocap_latency = -1.0;              // s, < 0: the scenario's
  double drop_from = -1.0, drop_to = -1.0;  // s, mocap frames sampled in [from, to) are not delivered
  double score_from = 1.0;                  // s
  std::uint64_t seed = 7;
};

FlightResult fly(const FlightOptions& o, const EstimatorParams& prm = {}) {
  auto sc = config::load_file<sim::Scenario>(kRoot / "config/scenarios/hover_push_wind.yaml");
  const auto veh = config::load_file<sim::VehicleParams>(kRoot / "config/vehicle/q450.yaml");
  sc.duration = o.duration;
  if (o.mocap_latency >= 0.0) sc.sensors.mocap.latency = o.mocap_latency;
  sim::Simulation sim(veh, sc, o.seed);
  const auto ccfg = config::load_file<control::ControllerConfig>(kRoot / "config/controller/pid.yaml");
  auto ctrl = control::make_controller("pid", ccfg);
  mixer::MixerParams mp;
  mp.geometry = veh.rotor_geometry();
  mp.omega_min = veh.omega_min;
  mp.omega_max = veh.omega_max;
  mixer::Mixer mix(mp);
  Estimator est(prm);
  FiniteDifference fd;
  Errors e_est, e_fd;
  FlightResult out;
  Vector4d omega = sim::hover_rotor_speeds(veh, sc.payload_attached);
  const double dt_ctrl = 1.0 / 250.0;
  double next = 0.0;
  const Setpoint sp = sc.target();
  while (!sim.done()) {
    const double t = sim.time();
    if (t >= next - 1e-9) {
      next += dt_ctrl;
      if (const auto w = ctrl->update(sim.truth(), sp, dt_ctrl, {})) omega = mix.allocate(*w).omega;
      if (t >= o.score_from) {
        const auto e = est.estimate(ns(t));
        EXPECT_TRUE(e.has_value()) << "t = " << t;
        if (e) {
          EXPECT_TRUE(e->x.q.allFinite() && e->x.qd.allFinite());
          e_est.add(e->x, sim.truth());
          e_fd.add(fd.state(), sim.truth());
          out.t.push_back(t);
          out.pose_valid.push_back(e->pose_valid);
          out.valid.push_back(e->valid);
          out.pos_err.push_back((e->x.q.head<3>() - sim.truth().q.head<3>()).norm());
          out.pos_std.push_back(e->q_std.head<3>().maxCoeff());
        }
      }
    }
    sim.step(omega);
    if (const auto& m = sim.imu()) est.add_imu(ImuMeasurement{ns(m->t_sample), m->gyro_B, m->accel_B});
    if (const auto& m = sim.mocap()) {
      const bool dropped = m->t_sample >= o.drop_from && m->t_sample < o.drop_to;
      if (!m->tracking_valid || dropped) {
        est.note_pose_dropout();
      } else {
        est.add_pose(PoseMeasurement{ns(m->t_sample), m->p_WB, m->q_WB});
        fd.pose(*m);
      }
    }
    if (const auto& s = sim.swing()) {
      est.add_swing_body(ns(s->t_sample), s->angle_B);
      fd.swing(*s);
    }
  }
  out.est = e_est.rms();
  out.fd = e_fd.rms();
  out.stats = est.stats();
  return out;
}

void print(const char* name, const Errors::Rms& r) {
  std::printf(
      "%-22s pos %.2f mm  vel %.1f mm/s  att %.3f deg  att rate %.2f deg/s  swing %.3f deg  swing rate %.2f deg/s\n",
      name, r.pos * 1e3, r.vel * 1e3, r.att_deg, r.att_rate_deg, r.swing_deg, r.swing_rate_deg);
}

TEST(EstimatorFlight, CableAnglesOfTheSimulatorInvertWithTheAttitude) {
  Vector8d q;
  q << 0.1, 0.2, 1.0, 0.15, -0.1, 0.7, 0.3, -0.2;
  const Vector2d beta = sim::cable_angles_body(q);
  const Vector2d a = swing_body_to_world(beta, math::R_WB(q[3], q[4], q[5]));
  EXPECT_NEAR(a.x(), q[6], 1e-12);
  EXPECT_NEAR(a.y(), q[7], 1e-12);
}

// The stated accuracy bounds (docs/estimator.md): hover_push_wind, default sensors, 1..8 s.
TEST(EstimatorFlight, RmsErrorsOnHoverPushWindWithinBoundsAndBetterThanFiniteDifferences) {
  const auto r = fly({});
  print("estimator", r.est);
  print("finite differences", r.fd);
  EXPECT_LT(r.est.pos, 0.002);           // m
  EXPECT_LT(r.est.vel, 0.03);            // m/s
  EXPECT_LT(r.est.att_deg, 0.3);         // deg
  EXPECT_LT(r.est.att_rate_deg, 2.0);    // deg/s
  EXPECT_LT(r.est.swing_deg, 0.5);       // deg
  EXPECT_LT(r.est.swing_rate_deg, 6.0);  // deg/s
  EXPECT_LT(r.est.pos, r.fd.pos);
  EXPECT_LT(r.est.vel, r.fd.vel);
  EXPECT_LT(r.est.att_deg, r.fd.att_deg);
  EXPECT_LT(r.est.att_rate_deg, r.fd.att_rate_deg);
  EXPECT_LT(r.est.swing_deg, r.fd.swing_deg);
  EXPECT_LT(r.est.swing_rate_deg, r.fd.swing_rate_deg);
  EXPECT_EQ(r.stats.rejected(), 0u);
  EXPECT_GT(r.stats.pose_dropouts, 0u);  // the scenario's 1 % dropouts happened and were predicted through
}

TEST(EstimatorFlight, MocapDelayedBy20msTheEstimateAtTheCurrentTimeIsStillGood) {
  FlightOptions o;
  o.mocap_latency = 0.020;
  const auto r = fly(o);
  print("estimator, mocap 20 ms", r.est);
  print("finite diff., 20 ms", r.fd);
  EXPECT_LT(r.est.pos, 0.003);
  EXPECT_LT(r.est.vel, 0.04);
  EXPECT_LT(r.est.att_deg, 0.35);
  EXPECT_LT(r.est.swing_deg, 0.6);
  EXPECT_LT(r.est.pos, 0.5 * r.fd.pos);  // the held raw pose lags by the latency
  EXPECT_GT(r.stats.repropagated_nodes, 0u);
}

TEST(EstimatorFlight, Mocap300msDropoutValidThenInvalidThenRecovers) {
  FlightOptions o;
  o.drop_from = 2.3;  // during the swing after the push
  o.drop_to = 2.6;
  EstimatorParams prm;
  prm.pose_timeout_s = 0.2;
  const auto r = fly(o, prm);
  bool valid_early = true, invalid_late = true, recovered = false;
  double worst_valid = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    // The last pose sampled before 2.3 s arrives ~8 ms later; 0.2 s after its sample time: invalid.
    if (t > 2.32 && t < 2.45) valid_early = valid_early && r.pose_valid[i];
    if (t > 2.52 && t < 2.6) invalid_late = invalid_late && !r.pose_valid[i];
    if (t > 2.65 && t < 2.7) recovered = recovered || r.pose_valid[i];
    if (t > 2.3 && t < 2.6 && r.pose_valid[i]) worst_valid = std::max(worst_valid, r.pos_err[i]);
    if (t > 2.8) {
      EXPECT_TRUE(r.pose_valid[i]) << t;
    }
  }
  EXPECT_TRUE(valid_early);
  EXPECT_TRUE(invalid_late);
  EXPECT_TRUE(recovered);
  EXPECT_LT(worst_valid, 0.01);  // m: dead reckoning on the IMU while still declared valid
  EXPECT_LT(r.est.pos, 0.004);
}

// Mocap lost for 3 s in flight (push and wind): the shipped settings dead-reckon on the
// modelled IMU, valid with an honest covariance (the error within its 3-sigma) up to
// pose_timeout_s (1 s) after the last pose, then not valid until mocap returns.
TEST(EstimatorFlight, MocapLostFor3sValidWithAnHonestCovarianceForOneSecondThenNot) {
  FlightOptions o;
  o.duration = 7.0;
  o.drop_from = 3.0;
  o.drop_to = 6.0;
  const EstimatorParams prm;
  const auto r = fly(o, prm);
  double worst_valid = 0.0;
  int valid_ticks = 0, invalid_ticks = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    if (t > 3.0 && t < 3.95) {
      EXPECT_TRUE(r.pose_valid[i]) << t;
      EXPECT_LT(r.pos_err[i], 3.0 * r.pos_std[i] + 0.001) << t;
      worst_valid = std::max(worst_valid, r.pos_err[i]);
      ++valid_ticks;
    }
    if (t > 4.05 && t < 6.0) {
      EXPECT_FALSE(r.pose_valid[i]) << t;
      ++invalid_ticks;
    }
    if (t > 6.1) {
      EXPECT_TRUE(r.pose_valid[i]) << t;
    }
  }
  EXPECT_GT(valid_ticks, 200);
  EXPECT_GT(invalid_ticks, 400);
  EXPECT_LT(worst_valid, 0.005);  // m, after up to 1 s on the IMU alone
}

}  // namespace
}  // namespace antiswing::estimator
