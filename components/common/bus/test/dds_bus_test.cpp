// Functional tests of the two DDS implementations of the bus, in one process (the
// cross-vendor tests over separate processes are in tests/integration/).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/bus/dds_profiles.hpp"
#include "antiswing/bus/fastdds_bus.hpp"

namespace antiswing::bus {
namespace {

using namespace std::chrono_literals;
// Distinct domain ids per test binary: ctest runs tests in parallel.
constexpr int kDomainFast = 40;
constexpr int kDomainCyclone = 41;
constexpr int kDomainTransient = 42;

TEST(DdsProfiles, DefaultToTheRepositoryLoopbackFilesWhenUnset) {
  ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  ::unsetenv("CYCLONEDDS_URI");
  const DdsProfiles p = apply_default_dds_profiles();
  EXPECT_TRUE(p.fastdds_defaulted);
  EXPECT_TRUE(p.cyclone_defaulted);
  const std::string dir = std::string(ANTISWING_SOURCE_DIR) + "/config/dds/";
  EXPECT_EQ(std::filesystem::canonical(p.fastdds_profiles_file),
            std::filesystem::canonical(dir + "fastdds_loopback.xml"));
  EXPECT_EQ(p.cyclonedds_uri, "file://" + std::filesystem::canonical(dir + "cyclonedds_loopback.xml").string());
}

TEST(DdsProfiles, LeaveAnExplicitChoiceAlone) {
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", "/dev/null/chosen.xml", 1);
  ::setenv("CYCLONEDDS_URI", "file:///dev/null/chosen.xml", 1);
  const DdsProfiles p = apply_default_dds_profiles();
  EXPECT_FALSE(p.fastdds_defaulted);
  EXPECT_FALSE(p.cyclone_defaulted);
  EXPECT_EQ(p.fastdds_profiles_file, "/dev/null/chosen.xml");
  EXPECT_EQ(p.cyclonedds_uri, "file:///dev/null/chosen.xml");
  ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  ::unsetenv("CYCLONEDDS_URI");
}

TEST(DdsProfiles, ConfigRootIsTheParentOfTheProfilesConfigDir) {
  ::unsetenv("ANTISWING_DDS_CONFIG_DIR");
  EXPECT_EQ(config_root(), std::filesystem::canonical(ANTISWING_SOURCE_DIR));
  // An explicit profile directory moves the root with it: <root>/config/dds -> <root>.
  const auto root = std::filesystem::path(::testing::TempDir()) / "antiswing_config_root";
  std::filesystem::create_directories(root / "config" / "dds");
  for (const char* f : {"fastdds_loopback.xml", "cyclonedds_loopback.xml"}) {
    std::ofstream(root / "config" / "dds" / f) << "<profiles/>\n";
  }
  ::setenv("ANTISWING_DDS_CONFIG_DIR", (root / "config" / "dds").c_str(), 1);
  EXPECT_EQ(config_root(), std::filesystem::canonical(root));
  ::unsetenv("ANTISWING_DDS_CONFIG_DIR");
  std::filesystem::remove_all(root);
}

TEST(FastDdsBus, PublishesAndReceivesOnOneParticipant) {
  FastDdsBus bus(kDomainFast, "dds_bus_test");
  EXPECT_EQ(bus.vendor(), "fastdds");
  auto pub = bus.publisher(topics::kMotors);
  auto sub = bus.subscriber(topics::kMotors);
  ASSERT_TRUE(pub.wait_for_readers(1, 5s));
  msg::MotorCommand m;
  m.omega({1.0, 2.0, 3.0, 4.5});
  m.armed(true);
  m.timestamp(123456789012345ULL);
  pub.publish(m);
  ASSERT_TRUE(sub.wait_for_sample(5s));
  EXPECT_EQ(sub.latest().omega()[3], 4.5);
  EXPECT_TRUE(sub.latest().armed());
  EXPECT_EQ(sub.latest().timestamp(), 123456789012345ULL);
}

TEST(CycloneParticipant, PublishesAndReceivesOnOneParticipant) {
  CycloneParticipant dp(kDomainCyclone);
  auto pub = dp.publisher(cyclone_topics::kSafetyStatus);
  auto sub = dp.subscriber(cyclone_topics::kSafetyStatus);
  ASSERT_TRUE(pub.wait_for_readers(1, 5s));
  antiswing_msg_SafetyStatus s{};
  s.state = antiswing_msg_SAFETY_FAILSAFE;
  s.violated_rules = 0x5u;
  set_text(s.reason, "tilt > 35 deg");
  pub.publish(s);
  ASSERT_TRUE(sub.wait_for_sample(5s));
  EXPECT_EQ(sub.latest().state, antiswing_msg_SAFETY_FAILSAFE);
  EXPECT_EQ(sub.latest().violated_rules, 0x5u);
  EXPECT_EQ(get_text(sub.latest().reason), "tilt > 35 deg");
}

TEST(FastDdsBus, StatusTopicsReachALateSubscriberInAnotherVendor) {
  // Transient-local on both sides: a Cyclone subscriber created after the write gets it.
  FastDdsBus bus(kDomainTransient, "dds_bus_test_transient");
  auto pub = bus.publisher(topics::kSetpoint);
  msg::Setpoint sp;
  sp.p_WB({0.25, -0.5, 1.0});
  sp.psi(-0.125);
  pub.publish(sp);
  CycloneParticipant dp(kDomainTransient);
  auto sub = dp.subscriber(cyclone_topics::kSetpoint);
  ASSERT_TRUE(sub.wait_for_sample(10s));
  EXPECT_EQ(sub.latest().p_WB[1], -0.5);
  EXPECT_EQ(sub.latest().psi, -0.125);
}

}  // namespace
}  // namespace antiswing::bus
