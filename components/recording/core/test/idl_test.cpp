#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "antiswing/recording/idl.hpp"
#include "cdr_builder.hpp"

namespace antiswing::recording {
namespace {

std::optional<std::string> project_idl(const std::string& name) {
  std::ifstream in(std::string(ANTISWING_SOURCE_DIR) + "/idl/" + name);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(IdlIncludes, InlinedOnceInDependencyOrder) {
  const std::map<std::string, std::string> files{
      {"root.idl", "#include \"b.idl\"\n#include <a.idl>\nmodule m { struct R { m::B b; m::A a; }; };\n"},
      {"b.idl", "#include \"a.idl\"\nmodule m { struct B { m::A a; }; };\n"},
      {"a.idl", "module m { struct A { double x; }; };\n"},
  };
  const auto load = [&](const std::string& n) -> std::optional<std::string> {
    const auto it = files.find(n);
    return it == files.end() ? std::nullopt : std::optional(it->second);
  };
  const std::string out = resolve_idl_includes("root.idl", load);
  EXPECT_EQ(out.find("#include"), std::string::npos);
  const auto a = out.find("struct A"), b = out.find("struct B"), r = out.find("struct R");
  ASSERT_NE(a, std::string::npos);
  EXPECT_LT(a, b);
  EXPECT_LT(b, r);
  EXPECT_EQ(out.find("struct A", a + 1), std::string::npos);  // once
  const auto schema = IdlSchema::parse(out);
  ASSERT_NE(schema.find("m::R"), nullptr);
  EXPECT_EQ(schema.find("m::R")->fields[0].struct_name, "m::B");
}

TEST(IdlIncludes, MissingFileAndCycleAreErrors) {
  const std::map<std::string, std::string> files{
      {"x.idl", "#include \"y.idl\"\n"}, {"y.idl", "#include \"x.idl\"\n"}, {"z.idl", "#include \"nope.idl\"\n"}};
  const auto load = [&](const std::string& n) -> std::optional<std::string> {
    const auto it = files.find(n);
    return it == files.end() ? std::nullopt : std::optional(it->second);
  };
  EXPECT_THROW(resolve_idl_includes("x.idl", load), IdlError);
  try {
    resolve_idl_includes("z.idl", load);
    FAIL();
  } catch (const IdlError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.idl"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("z.idl"), std::string::npos);
  }
}

TEST(Idl, FileNameOfType) {
  EXPECT_EQ(idl_file_for_type("antiswing::msg::VehicleState"), "vehicle_state.idl");
  EXPECT_EQ(idl_file_for_type("antiswing::msg::SimGroundTruth"), "sim_ground_truth.idl");
}

TEST(Idl, EveryProjectFileParses) {
  for (const char* f : {"vehicle_state.idl", "setpoint.idl", "safety_status.idl", "sim_command.idl", "imu_sample.idl",
                        "motor_command.idl", "component_status.idl", "mocap_pose.idl"}) {
    const auto text = resolve_idl_includes(f, project_idl);
    EXPECT_NO_THROW(IdlSchema::parse(text)) << f;
  }
  const auto s = IdlSchema::parse(*project_idl("safety_status.idl"));
  EXPECT_EQ(s.constants().at("antiswing::msg::SAFETY_KILL"), 3);
  ASSERT_NE(s.find("antiswing::msg::SafetyStatus"), nullptr);
}

TEST(Idl, OutsideTheSubsetIsAClearError) {
  EXPECT_THROW(IdlSchema::parse("struct S { string name; };"), IdlError);
  EXPECT_THROW(IdlSchema::parse("struct S { Unknown u; };"), IdlError);
  EXPECT_THROW(IdlSchema::parse("module m { struct S { double x; };"), IdlError);
}

TEST(Cdr, DecodesVehicleStateAsWritten) {
  const auto schema = IdlSchema::parse(*project_idl("vehicle_state.idl"));
  const double q[8] = {1, 2, 3, 0.1, 0.2, 0.3, 0.04, -0.05};
  const auto bytes = test::vehicle_state_cdr(123456789, q);
  const CdrSample s = decode_cdr(schema, "antiswing::msg::VehicleState", bytes);
  EXPECT_EQ(s.get("timestamp_sample")->u64, 123456789u);
  EXPECT_EQ(s.get("timestamp")->u64, 123456789u + 1000u);
  for (int i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(s.number("q[" + std::to_string(i) + "]"), q[i]);
    EXPECT_DOUBLE_EQ(s.number("qd[" + std::to_string(i) + "]"), 0.5 * q[i]);
  }
  EXPECT_EQ(s.number("valid"), 1.0);
  EXPECT_DOUBLE_EQ(s.number("q_std[7]"), 0.08);  // after the flags: 5 padding bytes, then 8-aligned
  EXPECT_DOUBLE_EQ(s.number("qd_std[0]"), 0.02);
  // Short and over-long buffers are errors.
  EXPECT_THROW(decode_cdr(schema, "VehicleState", std::span(bytes).first(bytes.size() - 1)), CdrError);
  auto longer = bytes;
  longer.resize(bytes.size() + 16);
  EXPECT_THROW(decode_cdr(schema, "VehicleState", longer), CdrError);
}

TEST(Cdr, SafetyStatusWithTextAndAlignment) {
  const auto schema = IdlSchema::parse(*project_idl("safety_status.idl"));
  test::CdrBuilder b;
  // state, previous_state, then u32 after two octets: 2 padding bytes; worst_rule then f64: 7.
  b.u64(5).u64(6).u8(2).u8(1).u32(0x11).u32(0x10).u8(3).f64(0.7).f64(0.5).u32(4).u64(9).chars("tilt 40 deg", 96);
  const auto s = decode_cdr(schema, "antiswing::msg::SafetyStatus", b.bytes());
  EXPECT_EQ(s.number("state"), 2.0);
  EXPECT_EQ(s.number("previous_state"), 1.0);
  EXPECT_EQ(s.number("violated_rules"), 17.0);
  EXPECT_EQ(s.number("cause_rules"), 16.0);
  EXPECT_EQ(s.number("worst_rule"), 3.0);
  EXPECT_DOUBLE_EQ(s.number("worst_value"), 0.7);
  EXPECT_DOUBLE_EQ(s.number("worst_limit"), 0.5);
  EXPECT_EQ(s.number("transitions"), 4.0);
  EXPECT_EQ(s.number("non_finite_samples"), 9.0);
  EXPECT_EQ(s.get("reason")->text, "tilt 40 deg");
}

TEST(Cdr, Xcdr2AlignsEightByteValuesToFour) {
  const auto schema = IdlSchema::parse("struct S { octet a; unsigned long b; double c; };");
  test::CdrBuilder b(4, 0x07);
  b.u8(9).u32(7).f64(2.5);  // c at payload offset 8 either way; b at 4
  EXPECT_DOUBLE_EQ(decode_cdr(schema, "S", b.bytes()).number("c"), 2.5);
  const auto s2 = IdlSchema::parse("struct S { unsigned long a; double c; };");
  test::CdrBuilder x2(4, 0x07), x1(8, 0x01);
  x2.u32(1).f64(3.5);  // c at 4
  x1.u32(1).f64(3.5);  // c at 8
  EXPECT_DOUBLE_EQ(decode_cdr(s2, "S", x2.bytes()).number("c"), 3.5);
  EXPECT_DOUBLE_EQ(decode_cdr(s2, "S", x1.bytes()).number("c"), 3.5);
  EXPECT_EQ(x2.bytes().size() + 4, x1.bytes().size());
}

TEST(Cdr, UnknownEncapsulationIsAnError) {
  const auto schema = IdlSchema::parse("struct S { double c; };");
  std::vector<std::uint8_t> b{0x00, 0x0A, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_THROW(decode_cdr(schema, "S", b), CdrError);
}

}  // namespace
}  // namespace antiswing::recording
