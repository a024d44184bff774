// The simulator's pot as an evdev stream: SwingFifoWriter frames read back through the
// swing sensor's port (DeviceEventStream), drops without a reader, and the node handing
// every payload/swing_raw sample to the sink.
#include "swing_fifo.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "antiswing/bus/fake_bus.hpp"
#include "antiswing/evdev/abs_frame.hpp"
#include "antiswing/evdev/event_stream.hpp"
#include "simulator_node.hpp"

namespace antiswing::sim {
namespace {

namespace fs = std::filesystem;

TEST(SwingFifo, FramesReadBackAsEvdevAndDroppedWithoutReader) {
  const auto dir = fs::path(::testing::TempDir()) / ("antiswing_swing_fifo_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto path = (dir / "pot").string();
  SwingFifoWriter w(path);  // creates the FIFO
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  w.write(1'000'000'000, 1, 2);
  EXPECT_EQ(w.frames_dropped(), 1u) << "no reader yet";
  evdev::DeviceEventStream r(path);
  ASSERT_EQ(r.open().status, evdev::OpenStatus::kOk);
  w.write(2'000'000'000, 300, 700);
  w.write(2'005'000'000, 301, 701);
  EXPECT_EQ(w.frames_written(), 2u);
  std::vector<evdev::InputEvent> ev;
  ASSERT_EQ(r.read(ev, 100).status, evdev::ReadStatus::kOk);
  evdev::AbsFrameDecoder d({evdev::kAbsX, evdev::kAbsY});
  std::vector<evdev::AbsFrame> frames;
  for (const auto& e : ev) {
    if (auto f = d.feed(e)) frames.push_back(*f);
  }
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].time_ns, 2'005'000'000);
  EXPECT_EQ(frames[1].value[0], 301);
  EXPECT_EQ(frames[1].value[1], 701);
  r.close();  // the reader goes away: EPIPE, dropped, no SIGPIPE death
  w.write(3'000'000'000, 1, 1);
  EXPECT_EQ(w.frames_dropped(), 2u);
  fs::remove_all(dir);
  EXPECT_THROW(SwingFifoWriter(dir.string() + "/missing_dir/pot"), std::runtime_error);
}

class RecordingSwingSink final : public SwingEventSink {
 public:
  void write(std::int64_t t_ns, std::int32_t x, std::int32_t y) override { frames.push_back({t_ns, x, y}); }
  struct F {
    std::int64_t t;
    std::int32_t x, y;
  };
  std::vector<F> frames;
};

TEST(SwingFifo, NodeHandsEveryPotSampleToTheSink) {
  bus::FakeBus bus;
  SimulatorConfig cfg;
  VehicleParams params;
  Scenario scenario;
  scenario.duration = 10.0;
  SimulatorNode node(bus, cfg, params, scenario, nullptr);
  RecordingSwingSink sink;
  node.set_swing_sink(&sink);
  std::int64_t t = 1'000'000'000;
  for (int k = 0; k < 100; ++k) node.step(t += 4'000'000);
  const auto raw = bus.published(bus::topics::kSwingRaw);
  ASSERT_GT(raw.size(), 10u);
  ASSERT_EQ(sink.frames.size(), raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    EXPECT_EQ(static_cast<std::uint64_t>(sink.frames[i].t), raw[i].timestamp_sample());
    EXPECT_EQ(sink.frames[i].x, raw[i].adc_x());
    EXPECT_EQ(sink.frames[i].y, raw[i].adc_y());
  }
}

}  // namespace
}  // namespace antiswing::sim
