#include "antiswing/bus/memory_bus.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace antiswing::bus {
namespace {

msg::VehicleState state_with_x(double x, std::uint64_t t_ns) {
  msg::VehicleState s;
  s.q()[0] = x;
  s.timestamp_sample(t_ns);
  s.timestamp(t_ns);
  return s;
}

TEST(MemoryBus, ASampleIsVisibleOnlyAfterTheInstantItWasPublishedAt) {
  MemoryBus bus;
  auto pub = bus.publisher(topics::kVehicleState);
  auto sub = bus.subscriber(topics::kVehicleState);
  bus.set_now(100);
  pub.publish(state_with_x(1.0, 100));
  EXPECT_EQ(sub.poll(), 0u) << "not at the same instant, whatever the step order";
  bus.set_now(101);
  EXPECT_EQ(sub.poll(), 1u);
  EXPECT_EQ(sub.latest().q()[0], 1.0);
  EXPECT_EQ(sub.poll(), 0u) << "taken once";
}

TEST(MemoryBus, ATopicLatencyDelaysVisibility) {
  MemoryBus bus;
  bus.set_latency("vehicle/state", 50);
  auto pub = bus.publisher(topics::kVehicleState);
  auto sub = bus.subscriber(topics::kVehicleState);
  auto other_pub = bus.publisher(topics::kSetpoint);
  auto other = bus.subscriber(topics::kSetpoint);
  bus.set_now(1000);
  pub.publish(state_with_x(2.0, 1000));
  other_pub.publish(msg::Setpoint{});
  bus.set_now(1050);
  EXPECT_EQ(sub.poll(), 0u);
  EXPECT_EQ(other.poll(), 1u) << "the latency is per topic";
  bus.set_now(1051);
  EXPECT_EQ(sub.poll(), 1u);
  EXPECT_THROW(bus.set_latency("x", -1), std::invalid_argument);
}

TEST(MemoryBus, ReadersKeepTheTopicsDepthOfVisibleSamples) {
  MemoryBus bus;
  auto pub = bus.publisher(topics::kVehicleState);
  auto sub = bus.subscriber(topics::kVehicleState);
  const auto depth = static_cast<std::size_t>(std::max(topics::kVehicleState.info.qos.depth, 1));
  for (int i = 0; i < 10; ++i) {
    bus.set_now(i);
    pub.publish(state_with_x(i, static_cast<std::uint64_t>(i)));
  }
  bus.set_now(100);
  std::vector<double> seen;
  sub.on_sample([&](const msg::VehicleState& s) { seen.push_back(s.q()[0]); });
  EXPECT_EQ(sub.poll(), depth);
  EXPECT_EQ(seen.back(), 9.0) << "keep-last: the newest survive";
  EXPECT_EQ(bus.publish_count("vehicle/state"), 10u);
}

TEST(MemoryBus, TransientLocalTopicsReachLateReaders) {
  MemoryBus bus;
  ASSERT_TRUE(topics::kComponentStatus.info.qos.transient_local);
  auto pub = bus.publisher(topics::kComponentStatus);
  bus.set_now(5);
  pub.publish(msg::ComponentStatus{});
  auto late = bus.subscriber(topics::kComponentStatus);
  bus.set_now(6);
  EXPECT_EQ(late.poll(), 1u);
}

TEST(MemoryBus, TheTapSeesEverySampleWithItsTopicAndTime) {
  MemoryBus bus;
  std::vector<std::pair<std::string, std::int64_t>> seen;
  bus.set_tap([&](const detail::ErasedTopic& t, const void* sample, std::int64_t t_ns) {
    seen.emplace_back(std::string(t.info->name), t_ns);
    EXPECT_EQ(static_cast<const msg::VehicleState*>(sample)->q()[0], 3.0);
  });
  auto pub = bus.publisher(topics::kVehicleState);  // no reader: still tapped
  bus.set_now(42);
  pub.publish(state_with_x(3.0, 42));
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].first, "vehicle/state");
  EXPECT_EQ(seen[0].second, 42);
}

}  // namespace
}  // namespace antiswing::bus
