// antiswing-record over Cyclone DDS on loopback with the test publisher: every published
// message recorded with its values; a SIGKILLed recorder leaves a file readable up to its last
// chunk, which `repair` completes; info and plot on good, truncated and corrupted files.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "antiswing/bus/topic_names.hpp"
#include "antiswing/recording/idl.hpp"
#include "antiswing/recording/mcap.hpp"
#include "child_process.hpp"
#include "process_fixture.hpp"

namespace antiswing::recording {
namespace {

using namespace std::chrono_literals;
using antiswing::testing::ChildProcess;
namespace fs = std::filesystem;

std::vector<std::uint8_t> slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Messages readable in `file` once it holds at least `n` (polled, bounded by `timeout`).
std::size_t wait_for_messages(const fs::path& file, std::size_t n, std::chrono::milliseconds timeout) {
  std::size_t seen = 0;
  for (auto end = std::chrono::steady_clock::now() + timeout; std::chrono::steady_clock::now() < end;) {
    seen = read_mcap(slurp(file)).messages.size();
    if (seen >= n) break;
    std::this_thread::sleep_for(20ms);
  }
  return seen;
}

/// Domains 110-113 belong to the recording tests (docs/dds.md); one per test, as ctest runs
/// discovered tests in parallel.
class RecordingProcess : public antiswing::testing::ProcessFixture {};

TEST_F(RecordingProcess, BadTopicIsBadInput) {
  expect_bad_input(RECORD_BIN, {"record", "--out", (dir_ / "x.mcap").string(), "--topics", "vehicle/state,nope"},
                   {"--topics", "nope"});
}

TEST_F(RecordingProcess, RecordsEveryPublishedMessageWithItsValues) {
  const fs::path file = dir_ / "run.mcap";
  const std::string domain = "110";
  ChildProcess rec({RECORD_BIN, "record", "--domain", domain, "--out", file.string()});
  ASSERT_TRUE(rec.wait_for_stdout("ready", 20s)) << rec.stderr_text();
  ChildProcess pub({PUBLISHER_BIN, "--domain", domain, "--count", "200", "--rate", "500"});
  ASSERT_EQ(pub.wait_for_exit(30s), 0) << pub.stderr_text();
  // vehicle/state is best-effort (no acknowledgement): wait until the recorder's chunks hold
  // every message, then stop it.
  EXPECT_EQ(wait_for_messages(file, 221, 10s), 221u);
  rec.terminate();
  ASSERT_EQ(rec.wait_for_exit(10s), 0) << rec.stderr_text();
  ASSERT_TRUE(rec.wait_for_stdout("recorded", 1s));

  const auto bytes = slurp(file);
  const McapContents c = read_mcap(bytes);
  ASSERT_TRUE(c.has_summary);
  std::map<std::string, std::vector<const McapMessage*>> by_topic;
  for (const auto& m : c.messages) by_topic[c.channels.at(m.channel_id).topic].push_back(&m);
  ASSERT_EQ(by_topic["vehicle/state"].size(), 200u);
  ASSERT_EQ(by_topic["setpoint"].size(), 1u);
  ASSERT_EQ(by_topic["safety/status"].size(), 20u);
  EXPECT_EQ(c.channels.size(), bus::topic_info::kAll.size());
  const auto& ch = *std::find_if(c.channels.begin(), c.channels.end(),
                                 [](const auto& p) { return p.second.topic == "vehicle/state"; });
  const IdlSchema schema = IdlSchema::parse(c.schemas.at(ch.second.schema_id).data);
  for (int k = 0; k < 200; ++k) {
    const McapMessage& m = *by_topic["vehicle/state"][static_cast<std::size_t>(k)];
    EXPECT_EQ(m.data[0], 0x00);
    EXPECT_EQ(m.data[1], 0x01);  // XCDR1 little endian, as Cyclone wrote it
    const CdrSample s = decode_cdr(schema, "antiswing::msg::VehicleState", m.data);
    const std::uint64_t ts = 1'000'000'000ull + 4'000'000ull * static_cast<std::uint64_t>(k);
    EXPECT_EQ(s.get("timestamp_sample")->u64, ts);
    EXPECT_EQ(m.publish_time, ts);
    EXPECT_DOUBLE_EQ(s.number("q[3]"), 0.3 + 0.001 * k);
    EXPECT_DOUBLE_EQ(s.number("qd[7]"), -(0.7 + 0.001 * k));
    EXPECT_EQ(s.number("valid"), k % 2 == 0 ? 1.0 : 0.0);
  }

  ChildProcess info({RECORD_BIN, "info", file.string()});
  ASSERT_EQ(info.wait_for_exit(10s), 0) << info.stderr_text();
  EXPECT_NE(info.stdout_text().find("vehicle/state"), std::string::npos);
  EXPECT_NE(info.stdout_text().find("200 msgs"), std::string::npos) << info.stdout_text();
  EXPECT_NE(info.stdout_text().find("antiswing::msg::SafetyStatus [omgidl]"), std::string::npos);

  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    ChildProcess plot({RECORD_BIN, "plot", file.string(), "--out", (dir_ / "plots").string()});
    ASSERT_EQ(plot.wait_for_exit(60s), 0) << plot.stderr_text();
    for (const char* png : {"position_error.png", "attitude_error.png", "swing_angles.png", "safety_state.png"}) {
      EXPECT_GT(fs::file_size(dir_ / "plots" / png), 1000u) << png;
    }
  }
}

TEST_F(RecordingProcess, KilledRecorderLeavesAFileReadableUpToItsLastChunk) {
  const fs::path file = dir_ / "killed.mcap";
  const std::string domain = "111";
  const fs::path cfg = dir_ / "recording.yaml";
  std::ofstream(cfg) << "chunk_period_s: 0.05\n";
  ChildProcess rec({RECORD_BIN, "record", "--domain", domain, "--config", cfg.string(), "--out", file.string(),
                    "--topics", "vehicle/state,setpoint,safety/status"});
  ASSERT_TRUE(rec.wait_for_stdout("ready", 20s)) << rec.stderr_text();
  ChildProcess pub({PUBLISHER_BIN, "--domain", domain, "--count", "150", "--rate", "500"});
  ASSERT_EQ(pub.wait_for_exit(30s), 0) << pub.stderr_text();
  // Wait (bounded) until every message is in complete chunks on disk, then SIGKILL.
  ASSERT_EQ(wait_for_messages(file, 166, 10s), 166u);
  ASSERT_EQ(::kill(rec.pid(), SIGKILL), 0);
  EXPECT_EQ(rec.wait_for_exit(5s), 128 + SIGKILL);

  const auto bytes = slurp(file);
  const McapContents c = read_mcap(bytes);
  EXPECT_TRUE(c.truncated);
  EXPECT_FALSE(c.has_summary);
  EXPECT_EQ(c.messages.size(), 166u);
  EXPECT_GT(c.chunk_count, 2u);
  // Cut inside a chunk (as a kill during a write would): the chunks before it are all there.
  const McapContents cut = read_mcap(std::span(bytes).first(bytes.size() / 2));
  EXPECT_TRUE(cut.truncated);
  EXPECT_LT(cut.messages.size(), c.messages.size());
  EXPECT_GT(cut.messages.size(), 0u);
  for (std::size_t i = 0; i < cut.messages.size(); ++i) EXPECT_EQ(cut.messages[i].data, c.messages[i].data);

  ChildProcess info({RECORD_BIN, "info", file.string()});
  ASSERT_EQ(info.wait_for_exit(10s), 0) << info.stderr_text();
  EXPECT_NE(info.stdout_text().find("WARNING: truncated"), std::string::npos);

  const fs::path fixed = dir_ / "fixed.mcap";
  ChildProcess repair({RECORD_BIN, "repair", file.string(), "--out", fixed.string()});
  ASSERT_EQ(repair.wait_for_exit(10s), 0) << repair.stderr_text();
  const McapContents r = read_mcap(slurp(fixed));
  EXPECT_TRUE(r.has_summary);
  EXPECT_EQ(r.messages.size(), 166u);
}

TEST_F(RecordingProcess, CorruptedFileIsAClearErrorFromInfoAndPlot) {
  VectorSink sink;
  McapWriterOptions o;
  o.compression = Compression::kNone;
  McapWriter w(sink, o);
  const auto ch = w.add_channel(w.add_schema("T", "omgidl", "struct T { double x; };"), "vehicle/state", "cdr");
  w.write_message(ch, 0, 1, 1, std::vector<std::uint8_t>(12, 7));
  w.finish();
  auto bytes = sink.data;
  const std::vector<std::uint8_t> needle(12, 7);
  const auto it = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(it, bytes.end());
  *it = 8;  // chunk CRC no longer matches
  const fs::path file = dir_ / "bad.mcap";
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  for (const char* cmd : {"info", "plot"}) {
    ChildProcess p({RECORD_BIN, cmd, file.string()});
    EXPECT_EQ(p.wait_for_exit(10s), 1) << cmd;
    EXPECT_NE(p.stderr_text().find("corrupt MCAP file: chunk CRC mismatch"), std::string::npos) << p.stderr_text();
  }
  const fs::path junk = dir_ / "junk.mcap";
  std::ofstream(junk) << "not a recording";
  ChildProcess p({RECORD_BIN, "info", junk.string()});
  EXPECT_EQ(p.wait_for_exit(10s), 1);
  EXPECT_NE(p.stderr_text().find("not an MCAP file"), std::string::npos) << p.stderr_text();
}

}  // namespace
}  // namespace antiswing::recording
