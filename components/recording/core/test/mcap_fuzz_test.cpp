// Mutation fuzzing of the reader: thousands of corrupted and truncated files (seeded), each
// must read or fail with McapError: no other exception, no crash, no out-of-bounds read (the
// ASan build runs this too).
#include <gtest/gtest.h>

#include <random>

#include "antiswing/recording/mcap.hpp"

namespace antiswing::recording {
namespace {

std::vector<std::uint8_t> base_file(Compression c) {
  VectorSink sink;
  McapWriterOptions o;
  o.compression = c;
  o.chunk_size = 300;
  McapWriter w(sink, o);
  const auto s = w.add_schema("T", "omgidl", "struct T { double x; };");
  const auto a = w.add_channel(s, "a", "cdr");
  const auto b = w.add_channel(s, "b", "cdr");
  for (int i = 0; i < 60; ++i) {
    std::vector<std::uint8_t> p(24, static_cast<std::uint8_t>(i));
    w.write_message(i % 2 ? a : b, static_cast<std::uint32_t>(i), 100u * static_cast<std::uint64_t>(i), 0, p);
  }
  w.finish();
  return sink.data;
}

void mutate(std::vector<std::uint8_t>& f, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 4);
  const auto pos = [&] { return std::uniform_int_distribution<std::size_t>(0, f.size() - 1)(rng); };
  const int k = kind(rng);
  if (k == 0) {  // flip bits
    for (int i = 0; i < 3; ++i) f[pos()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
  } else if (k == 1) {  // random byte
    f[pos()] = static_cast<std::uint8_t>(rng());
  } else if (k == 2) {  // truncate
    f.resize(pos());
  } else if (k == 3) {  // overwrite a length-like u64 with a huge value
    const std::size_t p = pos();
    for (std::size_t i = 0; i < 8 && p + i < f.size(); ++i) f[p + i] = 0xFF;
  } else {  // drop a range
    const std::size_t p = pos();
    const std::size_t n = std::min<std::size_t>(f.size() - p, rng() % 64);
    f.erase(f.begin() + static_cast<std::ptrdiff_t>(p), f.begin() + static_cast<std::ptrdiff_t>(p + n));
  }
}

TEST(McapFuzz, CorruptedFilesReadOrFailCleanly) {
  std::mt19937_64 rng(20261214);
  int ok = 0, errors = 0;
  for (const auto c : {Compression::kZstd, Compression::kLz4, Compression::kNone}) {
    const auto base = base_file(c);
    for (int i = 0; i < 1500; ++i) {
      auto f = base;
      const int n = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < n && !f.empty(); ++k) mutate(f, rng);
      try {
        const auto contents = read_mcap(f);
        ++ok;
        (void)contents;
        try {
          (void)repair_mcap(f, Compression::kZstd);
        } catch (const McapError&) {}
      } catch (const McapError& e) {
        ++errors;
        ASSERT_GT(std::string(e.what()).size(), 10u);
      }
    }
  }
  // Both outcomes occur (the mutations are not all harmless, nor all fatal).
  EXPECT_GT(ok, 100);
  EXPECT_GT(errors, 100);
}

}  // namespace
}  // namespace antiswing::recording
