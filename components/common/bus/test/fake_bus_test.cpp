#include "antiswing/bus/fake_bus.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace antiswing::bus {
namespace {

msg::VehicleState state_with_x(double x, std::uint64_t t_ns) {
  msg::VehicleState s;
  s.q()[0] = x;
  s.timestamp_sample(t_ns);
  s.timestamp(t_ns + 1);
  return s;
}

TEST(FakeBus, DeliversToEverySubscriberAtItsNextPoll) {
  FakeBus bus;
  auto pub = bus.publisher(topics::kVehicleState);
  auto a = bus.subscriber(topics::kVehicleState);
  auto b = bus.subscriber(topics::kVehicleState);
  EXPECT_EQ(pub.matched_readers(), 2);
  EXPECT_EQ(a.matched_writers(), 1);
  EXPECT_FALSE(a.has_sample());

  pub.publish(state_with_x(1.5, 100));
  EXPECT_FALSE(a.has_sample()) << "delivery happens in poll(), not in publish()";
  EXPECT_EQ(a.poll(), 1u);
  ASSERT_TRUE(a.has_sample());
  EXPECT_EQ(a.latest().q()[0], 1.5);
  EXPECT_EQ(a.latest().timestamp_sample(), 100u);
  EXPECT_EQ(a.poll(), 0u) << "a sample is taken once";
  EXPECT_EQ(b.poll(), 1u);
  EXPECT_EQ(b.latest().q()[0], 1.5);
}

TEST(FakeBus, KeepLastDepthDropsOlderSamplesForSlowReaders) {
  FakeBus bus;
  auto pub = bus.publisher(topics::kVehicleState);  // sensor preset, depth 1
  auto sub = bus.subscriber(topics::kVehicleState);
  pub.publish(state_with_x(1.0, 1));
  pub.publish(state_with_x(2.0, 2));
  pub.publish(state_with_x(3.0, 3));
  EXPECT_EQ(sub.poll(), 1u);
  EXPECT_EQ(sub.latest().q()[0], 3.0);
  EXPECT_EQ(sub.received(), 1u);
}

TEST(FakeBus, DeeperTopicsQueueInOrderAndCallTheCallbackPerSample) {
  FakeBus bus;
  auto pub = bus.publisher(topics::kSimCommand);  // depth 16
  auto sub = bus.subscriber(topics::kSimCommand);
  std::vector<std::uint32_t> seen;
  sub.on_sample([&](const msg::SimCommand& c) { seen.push_back(c.command_id()); });
  for (std::uint32_t i = 0; i < 5; ++i) {
    msg::SimCommand c;
    c.command_id(i);
    pub.publish(c);
  }
  EXPECT_EQ(sub.poll(), 5u);
  EXPECT_EQ(seen, (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(sub.latest().command_id(), 4u);
}

TEST(FakeBus, TransientLocalTopicsReachLateSubscribersVolatileOnesDoNot) {
  FakeBus bus;
  auto setpoint_pub = bus.publisher(topics::kSetpoint);     // status preset
  auto wrench_pub = bus.publisher(topics::kControlWrench);  // command preset (volatile)
  msg::Setpoint sp;
  sp.p_WB({0.0, 0.0, 1.0});
  setpoint_pub.publish(sp);
  wrench_pub.publish(msg::ControlWrench{});

  auto late_sp = bus.subscriber(topics::kSetpoint);
  auto late_wrench = bus.subscriber(topics::kControlWrench);
  EXPECT_EQ(late_sp.poll(), 1u);
  EXPECT_EQ(late_sp.latest().p_WB()[2], 1.0);
  EXPECT_EQ(late_wrench.poll(), 0u);
}

TEST(FakeBus, RecordsEveryPublishedSampleIncludingInjectedOnes) {
  FakeBus bus;
  auto pub = bus.publisher(topics::kVehicleState);
  pub.publish(state_with_x(1.0, 1));
  bus.inject(topics::kVehicleState, state_with_x(2.0, 2));
  EXPECT_EQ(bus.publish_count("vehicle/state"), 2u);
  const auto all = bus.published(topics::kVehicleState);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].q()[0], 1.0);
  EXPECT_EQ(all[1].q()[0], 2.0);
  EXPECT_EQ(bus.last_published(topics::kVehicleState)->q()[0], 2.0);
  EXPECT_FALSE(bus.last_published(topics::kMotors).has_value());
  EXPECT_EQ(pub.published(), 1u);
  bus.clear_history();
  EXPECT_EQ(bus.publish_count("vehicle/state"), 0u);
}

TEST(FakeBus, SubscriberDestroyedBeforePublisherIsUnregistered) {
  FakeBus bus;
  auto pub = bus.publisher(topics::kMotors);
  {
    auto sub = bus.subscriber(topics::kMotors);
    EXPECT_EQ(pub.matched_readers(), 1);
  }
  EXPECT_EQ(pub.matched_readers(), 0);
  pub.publish(msg::MotorCommand{});  // no dangling reader
  EXPECT_EQ(bus.publish_count("actuators/motors"), 1u);
}

TEST(Topics, NamesAreUniqueAndTypeNamesMatchTheGeneratedTypeSupport) {
  for (std::size_t i = 0; i < topic_info::kAll.size(); ++i) {
    for (std::size_t j = i + 1; j < topic_info::kAll.size(); ++j)
      EXPECT_NE(topic_info::kAll[i].name, topic_info::kAll[j].name);
    EXPECT_EQ(find_topic(topic_info::kAll[i].name), &topic_info::kAll[i]);
  }
  EXPECT_EQ(find_topic("no/such/topic"), nullptr);
  auto check = [](const auto& topic) {
    std::unique_ptr<eprosima::fastdds::dds::TopicDataType> t(topic.make_fastdds_type());
    EXPECT_EQ(std::string(t->getName()), std::string(topic.info.type_name));
  };
  check(topics::kMocapPose);
  check(topics::kImu);
  check(topics::kSwingRaw);
  check(topics::kSwing);
  check(topics::kVehicleState);
  check(topics::kSetpoint);
  check(topics::kControlWrench);
  check(topics::kControlStatus);
  check(topics::kMotors);
  check(topics::kSafetyStatus);
  check(topics::kComponentStatus);
  check(topics::kSimCommand);
  check(topics::kSimGroundTruth);
}

TEST(Topics, PresetsHaveTheDocumentedPolicies) {
  EXPECT_FALSE(topics::kMocapPose.info.qos.reliable);
  EXPECT_GT(topics::kMocapPose.info.qos.deadline_ns, 0);
  EXPECT_TRUE(topics::kMotors.info.qos.reliable);
  EXPECT_FALSE(topics::kMotors.info.qos.transient_local);
  EXPECT_TRUE(topics::kSafetyStatus.info.qos.reliable);
  EXPECT_TRUE(topics::kSafetyStatus.info.qos.transient_local);
}

TEST(Text, FixedCharFieldsRoundTripAndTruncate) {
  msg::ComponentStatus s;
  set_text(s.name(), "controller");
  EXPECT_EQ(get_text(s.name()), "controller");
  set_text(s.name(), std::string(100, 'x'));
  EXPECT_EQ(get_text(s.name()).size(), s.name().size() - 1);
}

}  // namespace
}  // namespace antiswing::bus
