// flight_report: the figures of a launched flight from its recording (synthetic recordings
// with the project's IDL as schema and hand-encoded CDR samples).
#include "antiswing/launch/flight_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace rec = antiswing::recording;
using antiswing::launch::flight_report;
using antiswing::launch::FlightReportOptions;
using antiswing::launch::format_report;

constexpr double kDeg = std::numbers::pi / 180.0;

/// XCDR1 little endian (encapsulation 00 01 00 00), each value aligned to its size.
class Cdr {
 public:
  Cdr() : b_{0x00, 0x01, 0x00, 0x00} {}
  template <class T>
  Cdr& put(T v) {
    while ((b_.size() - 4) % sizeof(T) != 0) b_.push_back(0);
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    b_.insert(b_.end(), raw, raw + sizeof(T));
    return *this;
  }
  Cdr& text(const std::string& s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) b_.push_back(i < s.size() ? static_cast<std::uint8_t>(s[i]) : 0);
    return *this;
  }
  std::vector<std::uint8_t> bytes() const { return b_; }

 private:
  std::vector<std::uint8_t> b_;
};

std::string idl(const std::string& file) {
  std::ifstream in(std::string(ANTISWING_SOURCE_DIR) + "/idl/" + file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class Recording {
 public:
  Recording() {
    add("sim/ground_truth", "antiswing::msg::SimGroundTruth", "sim_ground_truth.idl");
    add("actuators/status", "antiswing::msg::MixerStatus", "mixer_status.idl");
    add("safety/status", "antiswing::msg::SafetyStatus", "safety_status.idl");
    add("actuators/motors", "antiswing::msg::MotorCommand", "motor_command.idl");
    add("component/status", "antiswing::msg::ComponentStatus", "component_status.idl");
  }
  void heartbeat(std::uint64_t ts, const std::string& name, std::uint8_t health) {
    Cdr c;
    c.put(ts).put(ts).text(name, 32).put(250.0).put(0.004).put(0.005).put(0.0001);
    c.put(std::uint64_t{100}).put(std::uint64_t{0}).put(std::uint64_t{0}).put(health);
    message(4, ts, c.bytes());
  }
  void motors(std::uint64_t ts, bool armed) {
    Cdr c;
    c.put(ts).put(ts);
    for (int i = 0; i < 4; ++i) c.put(armed ? 800.0 : 0.0);
    c.put(std::uint8_t{armed ? std::uint8_t{1} : std::uint8_t{0}});
    message(3, ts, c.bytes());
  }
  void truth(std::uint64_t ts, const double q[8]) {
    Cdr c;
    c.put(ts).put(ts);
    for (int i = 0; i < 8; ++i) c.put(q[i]);
    for (int i = 0; i < 12; ++i) c.put(0.0);
    c.put(std::uint8_t{1});
    message(0, ts, c.bytes());
  }
  void mixer(std::uint64_t ts, std::uint8_t state) {
    Cdr c;
    c.put(ts).put(ts).put(state).put(std::uint8_t{0}).put(std::uint32_t{1}).put(std::uint32_t{0}).text("", 96);
    message(1, ts, c.bytes());
  }
  void safety(std::uint64_t ts, std::uint8_t state, const std::string& reason) {
    Cdr c;
    c.put(ts).put(ts).put(state).put(std::uint8_t{0}).put(std::uint32_t{0}).put(std::uint32_t{0});
    c.put(std::uint8_t{255}).put(0.0).put(0.0).put(std::uint32_t{0}).put(std::uint64_t{0}).text(reason, 96);
    message(2, ts, c.bytes());
  }
  rec::McapContents contents;

 private:
  void add(const std::string& topic, const std::string& type, const std::string& file) {
    const auto id = static_cast<std::uint16_t>(contents.channels.size() + 1);
    contents.schemas[id] = rec::McapSchema{.id = id, .name = type, .encoding = "omgidl", .data = idl(file)};
    contents.channels[static_cast<std::uint16_t>(id - 1)] = rec::McapChannel{.id = static_cast<std::uint16_t>(id - 1),
                                                                             .schema_id = id,
                                                                             .topic = topic,
                                                                             .message_encoding = "cdr",
                                                                             .metadata = {}};
  }
  void message(std::uint16_t channel, std::uint64_t ts, std::vector<std::uint8_t> data) {
    contents.messages.push_back(rec::McapMessage{
        .channel_id = channel, .sequence = 0, .log_time = ts, .publish_time = ts, .data = std::move(data)});
  }
};

constexpr std::uint64_t kT0 = 1'000'000'000'000;  // ns, arming
std::uint64_t at(double t_s) { return kT0 + static_cast<std::uint64_t>(std::llround(t_s * 1e9)); }

/// Held 1 s before arming, then 10 s armed at 100 Hz: x off by 2 cm, the push at 2 s (0.2 s)
/// swings alpha_x to 10 deg, decaying with a 1 s time constant from the end of the push.
Recording synthetic_flight() {
  Recording r;
  r.mixer(at(-1.0), 0);
  r.safety(at(-1.0), 0, "");
  for (int k = -100; k <= 1000; ++k) {
    const double t = k * 0.01;
    double q[8] = {0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    if (t >= 0.0) q[0] = 0.02;
    if (t >= 2.2) q[6] = 10.0 * kDeg * std::exp(-(t - 2.2));
    if (k == 0) r.mixer(at(0.0), 1);
    r.truth(at(t), q);
  }
  r.safety(at(9.0), 2, "FAILSAFE: swing_angle");
  r.mixer(at(10.0), 0);
  return r;
}

FlightReportOptions push_at_2s() {
  FlightReportOptions o;
  o.push_t_s = 2.0;
  o.push_duration_s = 0.2;
  return o;
}

TEST(FlightReport, RmsHoverAndSwingDampingOfTheArmedFlight) {
  const Recording r = synthetic_flight();
  const auto rep = flight_report(r.contents, push_at_2s());
  EXPECT_EQ(rep.source, "sim/ground_truth");
  ASSERT_TRUE(rep.armed);
  EXPECT_NEAR(rep.flight_s, 10.0, 1e-9);
  EXPECT_EQ(rep.samples, 1001u);  // the held second before arming is not in the flight
  EXPECT_NEAR(rep.rms_p_m[0], 0.02, 1e-12);
  EXPECT_NEAR(rep.rms_p_m[2], 0.0, 1e-12);
  EXPECT_NEAR(rep.hover_reached_s, 0.0, 1e-12);
  EXPECT_NEAR(rep.hover_max_error_m, 0.02, 1e-12);
  EXPECT_NEAR(rep.peak_swing_deg, 10.0, 0.11);
  // 10 exp(-tau) = 2 at tau = ln 5 = 1.609 s; samples every 10 ms.
  EXPECT_NEAR(rep.swing_damped_s, std::log(5.0), 0.011);
  EXPECT_GT(rep.rms_swing_deg[0], 0.5);
  EXPECT_EQ(rep.mixer_final_state, 0);
  EXPECT_EQ(rep.worst_safety_state, 2);
  ASSERT_EQ(rep.safety.size(), 2u);
  EXPECT_NEAR(rep.safety[1].t_s, 9.0, 1e-9);
  EXPECT_EQ(rep.safety[1].reason, "FAILSAFE: swing_angle");
  const std::string text = format_report(rep, push_at_2s());
  EXPECT_NE(text.find("flight: 10.0 s armed, 1001 samples of sim/ground_truth"), std::string::npos) << text;
  EXPECT_NE(text.find("| flight | 2.0 cm | 0.0 cm | 0.0 cm |"), std::string::npos) << text;
  EXPECT_NE(text.find("damped below 2 deg 1.6"), std::string::npos) << text;
}

/// A mixer stopped while ARMED at 5 s: held 1 s, armed at 0 and flown at 1 m, then the plant
/// falls freely after 5 s while the rest of the graph is still recorded. `tick(r, k, t)` adds
/// what the mixer publishes at each 10 ms step (its end-of-flight marker).
Recording stopped_while_armed_at_5s(const std::function<void(Recording&, int, double)>& tick) {
  Recording r;
  r.mixer(at(-1.0), 0);
  r.safety(at(-1.0), 0, "");
  for (int k = -100; k <= 800; ++k) {
    const double t = k * 0.01;
    double q[8] = {0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    if (t > 5.0) q[2] = 1.0 - 4.9 * (t - 5.0) * (t - 5.0);  // free fall after the mixer stopped
    if (k == 0) r.mixer(at(0.0), 1);
    tick(r, k, t);
    r.truth(at(t), q);
  }
  return r;
}

/// The flight of stopped_while_armed_at_5s ends at 5 s: neither the fall nor the monitor's
/// reaction to the stop is in its figures.
void expect_flight_ends_at_5s(Recording& r) {
  r.safety(at(5.1), 2, "FAILSAFE: liveness: mixer STOPPING");
  const auto rep = flight_report(r.contents, push_at_2s());
  ASSERT_TRUE(rep.armed);
  EXPECT_EQ(rep.mixer_final_state, 1);
  EXPECT_NEAR(rep.flight_s, 5.0, 1e-9);
  EXPECT_NEAR(rep.rms_p_m[2], 0.0, 1e-12);  // the fall is not in it
  EXPECT_EQ(rep.worst_safety_state, 0);     // nor the monitor's reaction to the stop
}

// The launcher stops the mixer first at the end of a run: its last status says ARMED, and the
// plant, without rotor commands, falls while the rest of the graph is still recorded. The flight
// ends with the last armed motor command, so the fall is not in its figures.
TEST(FlightReport, AMixerStoppedWhileArmedEndsTheFlightAtItsLastArmedCommand) {
  Recording r = stopped_while_armed_at_5s([](Recording& rec, int k, double t) {
    if (k >= 0 && t <= 5.0) rec.motors(at(t), true);
  });
  expect_flight_ends_at_5s(r);
}

// With `output: pwm` (hil.yaml, vehicle.yaml) the mixer publishes no actuators/motors: the end
// of its flight is its last heartbeat, HEALTH_STOPPING.
TEST(FlightReport, APwmMixerStoppedWhileArmedEndsTheFlightAtItsStoppingHeartbeat) {
  Recording r = stopped_while_armed_at_5s([](Recording& rec, int k, double t) {
    if (k % 100 != 0) return;
    rec.heartbeat(at(t), "estimator", 3);  // another component stopping ends nothing
    if (t < 5.0) rec.heartbeat(at(t), "mixer", 0);
  });
  r.heartbeat(at(5.0), "mixer", 3);
  expect_flight_ends_at_5s(r);
}

TEST(FlightReport, DampingIsMeasuredFromTheSwingsEquilibriumInTheWind) {
  // The payload hangs 3 deg off the vertical in the wind before and after the push; the push's
  // swing of 10 deg about that decays as in synthetic_flight(). The raw magnitude never drops
  // below 2 deg, the deviation from the pre-push mean does at ln 5 s (as antiswing eval).
  Recording r;
  r.mixer(at(-1.0), 0);
  r.safety(at(-1.0), 0, "");
  for (int k = -100; k <= 1000; ++k) {
    const double t = k * 0.01;
    double q[8] = {0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 3.0 * kDeg};
    if (t >= 2.2) q[6] = 10.0 * kDeg * std::exp(-(t - 2.2));
    if (k == 0) r.mixer(at(0.0), 1);
    r.truth(at(t), q);
  }
  r.mixer(at(10.0), 0);
  const auto rep = flight_report(r.contents, push_at_2s());
  ASSERT_TRUE(rep.armed);
  EXPECT_NEAR(rep.swing_damped_s, std::log(5.0), 0.011);
  EXPECT_NEAR(rep.peak_swing_deg, std::hypot(10.0, 3.0), 0.11);  // the peak stays the raw magnitude
}

TEST(FlightReport, ASwingThatIsStillLargeAtTheEndIsNotDamped) {
  FlightReportOptions o = push_at_2s();
  o.swing_limit_deg = 0.001;  // 10 exp(-7.8) = 0.004 deg at the end: still above
  const auto rep = flight_report(synthetic_flight().contents, o);
  EXPECT_TRUE(std::isnan(rep.swing_damped_s)) << rep.swing_damped_s;
  EXPECT_NE(format_report(rep, o).find("not damped below 0.001 deg"), std::string::npos);
}

TEST(FlightReport, ANeverArmedRecordingSaysSoAndOneWithoutStatesIsAnError) {
  Recording r;
  r.mixer(at(0.0), 0);
  const double q[8] = {0, 0, 1, 0, 0, 0, 0, 0};
  r.truth(at(0.1), q);
  const auto rep = flight_report(r.contents, {});
  EXPECT_FALSE(rep.armed);
  EXPECT_NE(format_report(rep, {}).find("the mixer never reported ARMED"), std::string::npos);
  Recording empty;
  empty.mixer(at(0.0), 1);
  EXPECT_THROW(flight_report(empty.contents, {}), rec::McapError);
}

}  // namespace
