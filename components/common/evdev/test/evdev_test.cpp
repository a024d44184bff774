// Unit tests of the evdev port: input_event records, partial reads, EV_SYN framing,
// SYN_DROPPED, and DeviceEventStream on a FIFO (writer closes and comes back) and a file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "antiswing/evdev/abs_frame.hpp"
#include "antiswing/evdev/event_stream.hpp"
#include "antiswing/evdev/input_event.hpp"

namespace antiswing::evdev {
namespace {

namespace fs = std::filesystem;

// Times in microseconds (the resolution of struct timeval), stored in ns.
InputEvent abs(std::int64_t t_us, std::uint16_t code, std::int32_t v) { return {t_us * 1000, kEvAbs, code, v}; }
InputEvent syn(std::int64_t t_us, std::uint16_t code = kSynReport) { return {t_us * 1000, kEvSyn, code, 0}; }

std::vector<InputEvent> frame(std::int64_t t, std::int32_t x, std::int32_t y) {
  return {abs(t, kAbsX, x), abs(t, kAbsY, y), syn(t)};
}

fs::path temp_dir() {
  auto d = fs::path(::testing::TempDir()) / ("antiswing_evdev_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(InputEvent, NativeRecordRoundTripsTimeTypeCodeValue) {
  EXPECT_EQ(event_size(), sizeof(long) == 8 ? 24u : event_size());
  const std::vector<InputEvent> in{{1'234'567'891'000LL, kEvAbs, kAbsY, -77}, {5'000, kEvSyn, kSynReport, 0}};
  const auto bytes = encode_events(in);
  ASSERT_EQ(bytes.size(), 2 * event_size());
  EventAssembler a;
  std::vector<InputEvent> out;
  EXPECT_EQ(a.feed(bytes, out), 2u);
  EXPECT_EQ(out, in);
}

TEST(InputEvent, AssemblerKeepsPartialRecordsAcrossReads) {
  std::vector<InputEvent> in;
  for (int i = 0; i < 5; ++i) {
    const auto f = frame(i * 1000, 100 + i, 200 - i);
    in.insert(in.end(), f.begin(), f.end());
  }
  const auto bytes = encode_events(in);
  // Every chunk size from 1 byte to more than a record: same events, nothing lost.
  for (std::size_t chunk = 1; chunk <= event_size() + 3; ++chunk) {
    EventAssembler a;
    std::vector<InputEvent> out;
    for (std::size_t pos = 0; pos < bytes.size(); pos += chunk) {
      const std::size_t n = std::min(chunk, bytes.size() - pos);
      a.feed(std::span<const std::uint8_t>(bytes.data() + pos, n), out);
    }
    EXPECT_EQ(out, in) << "chunk " << chunk;
    EXPECT_EQ(a.pending_bytes(), 0u);
  }
  EventAssembler a;
  std::vector<InputEvent> out;
  a.feed(std::span<const std::uint8_t>(bytes.data(), 10), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(a.clear(), 10u);
}

TEST(InputEvent, AssemblerResynchronisesAfterGarbage) {
  const auto good = encode_events(frame(12'345'678'901, 100, 200));  // realistic stamps (12345.678901 s)
  std::vector<std::uint8_t> bytes(good.begin(), good.end());
  // 13 bytes of garbage (not a multiple of a record), then good records again.
  for (int i = 0; i < 13; ++i) bytes.push_back(static_cast<std::uint8_t>(0xf0 + i));
  const auto more = encode_events(frame(12'345'683'901, 101, 201));
  bytes.insert(bytes.end(), more.begin(), more.end());
  EventAssembler a;
  std::vector<InputEvent> out;
  a.feed(bytes, out);
  ASSERT_GE(out.size(), 6u);
  EXPECT_EQ(std::vector<InputEvent>(out.begin(), out.begin() + 3), frame(12'345'678'901, 100, 200));
  EXPECT_EQ(std::vector<InputEvent>(out.end() - 3, out.end()), frame(12'345'683'901, 101, 201)) << "aligned again";
  EXPECT_GT(a.skipped_bytes(), 0u);
}

TEST(AbsFrame, FrameAtSynReportWithBothAxesAndHeldValues) {
  AbsFrameDecoder d({kAbsX, kAbsY});
  EXPECT_FALSE(d.feed(abs(1, kAbsX, 10)));
  EXPECT_FALSE(d.feed(syn(1))) << "axis 1 still unknown";
  EXPECT_EQ(d.counters().incomplete, 1u);
  EXPECT_FALSE(d.feed(abs(2, kAbsY, 20)));
  const auto f = d.feed(syn(2));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->time_ns, 2000);
  EXPECT_EQ(f->value[0], 10) << "held from the first frame";
  EXPECT_EQ(f->value[1], 20);
  EXPECT_FALSE(f->changed[0]);
  EXPECT_TRUE(f->changed[1]);
  // Values of an open frame are not visible before its SYN_REPORT; the last one wins.
  d.feed(abs(3, kAbsX, 11));
  d.feed(abs(3, kAbsX, 12));
  d.feed({3000, kEvKey, 0x120, 1});  // a button: ignored
  d.feed(abs(3, 0x05, 9));           // another axis: ignored
  const auto g = d.feed(syn(3));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->value[0], 12);
  EXPECT_EQ(g->value[1], 20);
  EXPECT_EQ(d.counters().ignored, 2u);
  EXPECT_EQ(d.counters().frames, 2u);
}

TEST(AbsFrame, SynDroppedDiscardsUpToTheNextReportAndNeedsAResync) {
  AbsFrameDecoder d({kAbsX, kAbsY});
  for (const auto& e : frame(1, 10, 20)) d.feed(e);
  d.feed(abs(2, kAbsX, 99));
  EXPECT_FALSE(d.feed(syn(2, kSynDropped)));
  EXPECT_FALSE(d.feed(abs(3, kAbsX, 98)));
  EXPECT_FALSE(d.feed(syn(3))) << "the report that closes the dropped window gives no frame";
  EXPECT_TRUE(d.resync_needed());
  EXPECT_EQ(d.counters().syn_dropped, 1u);
  EXPECT_EQ(d.counters().discarded_events, 2u);
  // Only x seen again: y unknown after the drop, no frame.
  d.feed(abs(4, kAbsX, 30));
  EXPECT_FALSE(d.feed(syn(4)));
  // Re-read from the device (EVIOCGABS): frames resume.
  d.set_value(1, 40);
  d.resync_done();
  d.feed(abs(5, kAbsX, 31));
  const auto f = d.feed(syn(5));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->value[0], 31);
  EXPECT_EQ(f->value[1], 40);
}

TEST(MemoryEventStream, PartialReadsDisconnectAndReopen) {
  MemoryEventStream s;
  s.set_present(false);
  EXPECT_EQ(s.open().status, OpenStatus::kMissing);
  s.set_present(true);
  ASSERT_EQ(s.open().status, OpenStatus::kOk);
  s.set_read_chunk(7);
  s.push(frame(1, 1, 2));
  std::vector<InputEvent> out;
  const auto r = s.read(out, 100);
  EXPECT_EQ(r.status, ReadStatus::kOk);
  EXPECT_EQ(out, frame(1, 1, 2));
  s.push_bytes(std::vector<std::uint8_t>(5, 0xab));  // a partial record, then unplugged
  (void)s.read(out, 100);
  s.set_present(false);
  EXPECT_EQ(s.read(out, 100).status, ReadStatus::kDisconnected);
  s.close();
  EXPECT_EQ(s.dropped_bytes(), 5u);
  EXPECT_EQ(s.open().status, OpenStatus::kMissing);
  s.set_present(true);
  EXPECT_EQ(s.open().status, OpenStatus::kOk);
  EXPECT_EQ(s.opens(), 2u);
  // A FIFO-like writer: queued data first, then EOF; the partial tail is dropped.
  s.push(frame(2, 3, 4));
  s.push_bytes(std::vector<std::uint8_t>(3, 0));
  s.set_writer(false);
  out.clear();
  EXPECT_EQ(s.read(out, 100).status, ReadStatus::kNoWriter);
  EXPECT_EQ(out, frame(2, 3, 4));
  EXPECT_EQ(s.dropped_bytes(), 8u);
  s.set_writer(true);
  EXPECT_EQ(s.read(out, 100).status, ReadStatus::kOk);
}

TEST(DeviceEventStream, MissingPathAndDirectoryAreReported) {
  const auto dir = temp_dir();
  DeviceEventStream missing((dir / "no_such_event").string());
  const auto r = missing.open();
  EXPECT_EQ(r.status, OpenStatus::kMissing);
  EXPECT_NE(r.message.find("No such file"), std::string::npos) << r.message;
  DeviceEventStream d(dir.string());
  EXPECT_EQ(d.open().status, OpenStatus::kError);
  EXPECT_FALSE(d.is_open());
  fs::remove_all(dir);
}

TEST(DeviceEventStream, FifoPartialWritesWriterGoneAndBack) {
  const auto dir = temp_dir();
  const auto path = (dir / "pot.fifo").string();
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  DeviceEventStream s(path);
  ASSERT_EQ(s.open().status, OpenStatus::kOk) << "a FIFO opens for reading without a writer";
  EXPECT_FALSE(s.is_char_device());
  EXPECT_FALSE(s.abs_info(kAbsX)) << "a FIFO has no EVIOCGABS: ranges come from config";

  int w = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(w, 0);
  std::vector<InputEvent> out;
  EXPECT_EQ(s.read(out, 100).status, ReadStatus::kOk) << "writer present, no data: would block";
  EXPECT_TRUE(out.empty());
  const auto bytes = encode_events(frame(7'000, 300, 700));
  // Half a frame, read, then the rest: the record split across writes is reassembled.
  const std::size_t half = bytes.size() / 2 + 3;
  ASSERT_EQ(::write(w, bytes.data(), half), static_cast<ssize_t>(half));
  EXPECT_EQ(s.read(out, 100).status, ReadStatus::kOk);
  EXPECT_EQ(out.size(), half / event_size());
  ASSERT_EQ(::write(w, bytes.data() + half, bytes.size() - half), static_cast<ssize_t>(bytes.size() - half));
  EXPECT_EQ(s.read(out, 100).status, ReadStatus::kOk);
  EXPECT_EQ(out, frame(7'000, 300, 700));

  // The writer closes: EOF = no writer.
  ::close(w);
  out.clear();
  const auto r = s.read(out, 100);
  EXPECT_EQ(r.status, ReadStatus::kNoWriter);
  EXPECT_NE(r.message.find("end of stream"), std::string::npos);
  // A new writer connects to the same read end: frames flow without a reopen.
  w = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(w, 0);
  const auto b1 = encode_events(frame(7'500, 1, 2));
  ASSERT_EQ(::write(w, b1.data(), b1.size()), static_cast<ssize_t>(b1.size()));
  EXPECT_EQ(s.read(out, 100).status, ReadStatus::kOk);
  EXPECT_EQ(out, frame(7'500, 1, 2));
  // The writer closes in the middle of a record: the reader closes, the tail is dropped.
  ASSERT_EQ(::write(w, bytes.data(), 5), 5);
  ::close(w);
  out.clear();
  EXPECT_EQ(s.read(out, 100).status, ReadStatus::kNoWriter);
  s.close();
  EXPECT_EQ(s.dropped_bytes(), 5u);

  // Reopened (the FIFO may have been re-created), a new writer, whole frames again.
  ASSERT_EQ(s.open().status, OpenStatus::kOk);
  w = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(w, 0);
  const auto b2 = encode_events(frame(8'000, 301, 701));
  ASSERT_EQ(::write(w, b2.data(), b2.size()), static_cast<ssize_t>(b2.size()));
  EXPECT_EQ(s.read(out, 100).status, ReadStatus::kOk);
  EXPECT_EQ(out, frame(8'000, 301, 701));
  ::close(w);
  s.close();
  fs::remove_all(dir);
}

TEST(DeviceEventStream, RegularFileIsARecordingThatEnds) {
  const auto dir = temp_dir();
  const auto path = dir / "recording.bin";
  const auto bytes = encode_events(frame(1, 2, 3));
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  DeviceEventStream s(path.string());
  ASSERT_EQ(s.open().status, OpenStatus::kOk);
  std::vector<InputEvent> out;
  EXPECT_EQ(s.read(out, 100).status, ReadStatus::kNoWriter);
  EXPECT_EQ(out, frame(1, 2, 3));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace antiswing::evdev
