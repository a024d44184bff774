#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "antiswing/recording/flight_plot.hpp"
#include "antiswing/recording/idl.hpp"
#include "cdr_builder.hpp"

namespace antiswing::recording {
namespace {

std::string idl(const std::string& name) {
  std::ifstream in(std::string(ANTISWING_SOURCE_DIR) + "/idl/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(FlightPlot, ErrorsAgainstTheSetpointInForceAndSafetySteps) {
  VectorSink sink;
  McapWriter w(sink, {});
  const auto vs = w.add_channel(w.add_schema("antiswing::msg::VehicleState", "omgidl", idl("vehicle_state.idl")),
                                "vehicle/state", "cdr");
  const auto sp =
      w.add_channel(w.add_schema("antiswing::msg::Setpoint", "omgidl", idl("setpoint.idl")), "setpoint", "cdr");
  const auto ss = w.add_channel(w.add_schema("antiswing::msg::SafetyStatus", "omgidl", idl("safety_status.idl")),
                                "safety/status", "cdr");
  auto setpoint = [](double z) {
    test::CdrBuilder b;
    b.u64(0).u64(0).f64(0.0).f64(0.0).f64(z).f64(0.0);
    return b.bytes();
  };
  auto safety = [](std::uint8_t st) {
    test::CdrBuilder b;
    b.u64(0).u64(0).u8(st).u8(0).u32(0).u32(0).u8(255).f64(0.0).f64(0.0).u32(0).u64(0).chars(st ? "tilt" : "", 96);
    return b.bytes();
  };
  w.write_message(sp, 0, 10, 0, setpoint(1.0));
  w.write_message(ss, 0, 10, 0, safety(0));
  for (int i = 0; i < 10; ++i) {
    const double q[8] = {0.1, 0, 1.5, 0, 0, 0, 0.01 * i, 0};
    const std::uint64_t t = 1'000'000'000 + static_cast<std::uint64_t>(i) * 100'000'000;
    w.write_message(vs, static_cast<std::uint32_t>(i), 20 + static_cast<std::uint64_t>(i) * 10, t,
                    test::vehicle_state_cdr(t, q));
    if (i == 4) w.write_message(sp, 1, 65, 0, setpoint(2.0));
    if (i == 6) w.write_message(ss, 1, 85, 0, safety(2));
  }
  w.finish();
  const FlightTrace tr = extract_flight_trace(read_mcap(sink.data));
  ASSERT_EQ(tr.rows.size(), 10u);
  EXPECT_TRUE(tr.had_setpoint);
  EXPECT_DOUBLE_EQ(tr.rows[0].t, 0.0);
  EXPECT_NEAR(tr.rows[9].t, 0.9, 1e-12);
  EXPECT_NEAR(tr.rows[0].e_p[0], 0.1, 1e-12);
  EXPECT_NEAR(tr.rows[4].e_p[2], 0.5, 1e-12);   // set-point 1.0 until after row 4
  EXPECT_NEAR(tr.rows[5].e_p[2], -0.5, 1e-12);  // then 2.0
  EXPECT_NEAR(tr.rows[9].alpha_x_deg, 0.09 * 180.0 / 3.14159265358979, 1e-9);
  ASSERT_EQ(tr.safety.size(), 2u);
  EXPECT_EQ(tr.safety[1].state, 2);
  EXPECT_EQ(tr.safety[1].reason, "tilt");
  const std::string csv = safety_csv(tr);
  EXPECT_NE(csv.find(",2\n"), std::string::npos);
  EXPECT_NE(flight_csv(tr).find("t,ex,ey,ez"), std::string::npos);
  EXPECT_NE(flight_gnuplot_script("x", true).find("safety_state.png"), std::string::npos);
}

TEST(FlightPlot, RecordingWithoutVehicleStateIsAClearError) {
  VectorSink sink;
  McapWriter w(sink, {});
  w.add_channel(w.add_schema("antiswing::msg::Setpoint", "omgidl", idl("setpoint.idl")), "setpoint", "cdr");
  w.finish();
  EXPECT_THROW(extract_flight_trace(read_mcap(sink.data)), McapError);
}

}  // namespace
}  // namespace antiswing::recording
