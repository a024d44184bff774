// Cross-vendor interoperability over separate processes: every IDL type written by Fast DDS
// is read by Cyclone DDS and the reverse, every field compared exactly (interop_fields.hpp).
#include <gtest/gtest.h>

#include <string>

#include "child_process.hpp"

namespace {
using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;

void run_pair(const std::string& writer_bin, const std::string& reader_bin, int domain) {
  const std::string d = std::to_string(domain);
  ChildProcess reader({reader_bin, "read", d});
  ASSERT_TRUE(reader.wait_for_stdout("subscribed", 20s)) << reader.stderr_text();
  ChildProcess writer({writer_bin, "write", d});
  const auto rc = reader.wait_for_exit(40s);
  ASSERT_TRUE(rc.has_value()) << "reader timed out\n" << reader.stdout_text() << reader.stderr_text();
  EXPECT_EQ(*rc, 0) << "reader:\n"
                    << reader.stdout_text() << reader.stderr_text() << "writer:\n"
                    << writer.stdout_text() << writer.stderr_text();
  // Every type reported OK, none BAD or MISSING.
  const std::string& out = reader.stdout_text();
  for (const char* type :
       {"MocapPose", "ImuSample", "SwingRaw", "SwingState", "VehicleState", "Setpoint", "ControlWrench",
        "ControllerStatus", "MotorCommand", "SafetyStatus", "ComponentStatus", "SimCommand", "SimGroundTruth",
        "AllocationStatus", "ArmingCommand", "MixerStatus", "MocapStatus"}) {
    EXPECT_NE(out.find(std::string("OK ") + type + "\n"), std::string::npos) << type << "\n" << out;
  }
  EXPECT_EQ(out.find("BAD"), std::string::npos) << out;
  writer.terminate();
  EXPECT_EQ(writer.wait_for_exit(10s), 0) << writer.stdout_text() << writer.stderr_text();
}

TEST(Interop, EveryTypeFromFastDdsToCycloneKeepsEveryField) { run_pair(INTEROP_FASTDDS_BIN, INTEROP_CYCLONE_BIN, 50); }

TEST(Interop, EveryTypeFromCycloneToFastDdsKeepsEveryField) { run_pair(INTEROP_CYCLONE_BIN, INTEROP_FASTDDS_BIN, 51); }

TEST(Interop, ACorruptedFieldIsDetected) {
  // The checker must be able to fail: a reader expecting other values (same process kind on
  // both sides, seeds shifted by the writer's environment) reports BAD.
  ChildProcess reader({INTEROP_CYCLONE_BIN, "read", "52"});
  ASSERT_TRUE(reader.wait_for_stdout("subscribed", 20s));
  ChildProcess writer({INTEROP_FASTDDS_BIN, "write", "52"}, {"ANTISWING_INTEROP_SEED_OFFSET=1"});
  const auto rc = reader.wait_for_exit(40s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1) << reader.stdout_text();
  EXPECT_NE(reader.stdout_text().find("BAD MocapPose timestamp_sample"), std::string::npos) << reader.stdout_text();
}

}  // namespace
