#include <gtest/gtest.h>

#include <string>

#include "antiswing/recording/mcap.hpp"

namespace antiswing::recording {
namespace {

std::vector<std::uint8_t> payload(int i) {
  std::vector<std::uint8_t> p(20 + static_cast<std::size_t>(i % 7));
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = static_cast<std::uint8_t>(i * 31 + static_cast<int>(k));
  return p;
}

/// A file with two channels, `n` messages, chunks of about `chunk` bytes.
std::vector<std::uint8_t> sample_file(Compression c, int n, std::size_t chunk = 512, bool finish = true) {
  VectorSink sink;
  McapWriterOptions o;
  o.compression = c;
  o.chunk_size = chunk;
  McapWriter w(sink, o);
  const auto s = w.add_schema("antiswing::msg::A", "omgidl",
                              "module antiswing { module msg { @final struct A { double x; }; }; };");
  const auto a = w.add_channel(s, "a", "cdr", {{"k", "v"}});
  const auto b = w.add_channel(s, "b", "cdr");
  for (int i = 0; i < n; ++i) {
    w.write_message(i % 3 == 0 ? b : a, static_cast<std::uint32_t>(i), 1000 + 10 * static_cast<std::uint64_t>(i),
                    500 + static_cast<std::uint64_t>(i), payload(i));
  }
  if (finish) w.finish();
  return sink.data;
}

TEST(Crc32, CheckValueOfTheStandard) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}), 0xCBF43926u);
  // Continuation equals one pass.
  const auto a = crc32({reinterpret_cast<const std::uint8_t*>(s.data()), 4});
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s.data()) + 4, 5}, a), 0xCBF43926u);
}

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, EveryMessageBackWithSummaryAndIndexConsistent) {
  const auto file = sample_file(GetParam(), 300);
  const McapContents c = read_mcap(file);
  EXPECT_TRUE(c.has_summary);
  EXPECT_FALSE(c.truncated);
  ASSERT_EQ(c.messages.size(), 300u);
  EXPECT_GT(c.chunk_count, 5u);
  EXPECT_EQ(c.compression_chunks.at(compression_name(GetParam())), c.chunk_count);
  ASSERT_TRUE(c.statistics);
  EXPECT_EQ(c.statistics->message_count, 300u);
  EXPECT_EQ(c.statistics->channel_message_counts.at(1), 100u);  // channel b: i % 3 == 0
  EXPECT_EQ(c.statistics->message_start_time, 1000u);
  EXPECT_EQ(c.statistics->message_end_time, 1000u + 2990u);
  ASSERT_EQ(c.channels.size(), 2u);
  EXPECT_EQ(c.channels.at(0).topic, "a");
  EXPECT_EQ(c.channels.at(0).metadata.at("k"), "v");
  EXPECT_EQ(c.schemas.at(1).encoding, "omgidl");
  for (int i = 0; i < 300; ++i) {
    const auto& m = c.messages[static_cast<std::size_t>(i)];
    EXPECT_EQ(m.sequence, static_cast<std::uint32_t>(i));
    EXPECT_EQ(m.log_time, 1000u + 10u * static_cast<std::uint64_t>(i));
    EXPECT_EQ(m.publish_time, 500u + static_cast<std::uint64_t>(i));
    EXPECT_EQ(m.data, payload(i));
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(Compression::kZstd, Compression::kLz4, Compression::kNone));

TEST(Mcap, FileStartsAndEndsWithMagic) {
  const auto f = sample_file(Compression::kZstd, 3);
  const std::vector<std::uint8_t> magic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  EXPECT_TRUE(std::equal(magic.begin(), magic.end(), f.begin()));
  EXPECT_TRUE(std::equal(magic.begin(), magic.end(), f.end() - 8));
}

TEST(Mcap, UnfinishedWriterLeavesEveryCompleteChunkReadable) {
  const auto f = sample_file(Compression::kZstd, 203, 512, /*finish=*/false);
  const McapContents c = read_mcap(f);
  EXPECT_TRUE(c.truncated);
  EXPECT_FALSE(c.has_summary);
  EXPECT_GT(c.messages.size(), 150u);  // all but the open chunk's
  EXPECT_LT(c.messages.size(), 203u);
}

TEST(Mcap, EveryTruncationReadsAPrefixOfCompleteChunks) {
  const auto full = sample_file(Compression::kLz4, 120);
  const McapContents all = read_mcap(full);
  std::size_t last = 0;
  for (std::size_t n = 8; n < full.size(); n += 7) {
    const std::span<const std::uint8_t> cut(full.data(), n);
    const McapContents c = read_mcap(cut);
    ASSERT_TRUE(c.truncated) << n;
    ASSERT_LE(c.messages.size(), all.messages.size());
    ASSERT_GE(c.messages.size(), last) << "a longer prefix reads fewer messages at " << n;
    last = c.messages.size();
    for (std::size_t i = 0; i < c.messages.size(); ++i) ASSERT_EQ(c.messages[i].data, all.messages[i].data);
  }
  EXPECT_EQ(last, all.messages.size());
}

TEST(Mcap, RepairWritesASummaryForTheReadablePart) {
  const auto f = sample_file(Compression::kZstd, 200, 512, false);
  const auto cut = read_mcap(f);
  const auto repaired = repair_mcap(f, Compression::kLz4);
  const McapContents c = read_mcap(repaired);
  EXPECT_TRUE(c.has_summary);
  EXPECT_FALSE(c.truncated);
  ASSERT_EQ(c.messages.size(), cut.messages.size());
  EXPECT_EQ(c.statistics->message_count, cut.messages.size());
  EXPECT_EQ(c.channels.at(1).topic, "b");
  for (std::size_t i = 0; i < c.messages.size(); ++i) EXPECT_EQ(c.messages[i].data, cut.messages[i].data);
}

TEST(Mcap, ChunkCrcMismatchIsAnError) {
  auto f = sample_file(Compression::kNone, 50);
  // Flip one payload byte of the first message inside the first (uncompressed) chunk.
  const McapContents c = read_mcap(f);
  const auto& first = c.messages.front().data;
  const auto it = std::search(f.begin(), f.end(), first.begin(), first.end());
  ASSERT_NE(it, f.end());
  *it ^= 0xFF;
  EXPECT_THROW(read_mcap(f), McapError);
}

TEST(Mcap, SummaryCrcMismatchIsAnError) {
  auto f = sample_file(Compression::kZstd, 50);
  f[f.size() - 8 - 12] ^= 0x01;  // inside footer's summary_offset_start... covered by the CRC
  EXPECT_THROW(read_mcap(f), McapError);
}

TEST(Mcap, NotAnMcapFileIsAnError) {
  const std::vector<std::uint8_t> junk{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'};
  try {
    read_mcap(junk);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos);
  }
}

TEST(Mcap, MessageOnUnknownChannelIsRefusedByTheWriter) {
  VectorSink sink;
  McapWriter w(sink, {});
  EXPECT_THROW(w.write_message(7, 0, 0, 0, {}), std::invalid_argument);
}

}  // namespace
}  // namespace antiswing::recording
