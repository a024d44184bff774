#pragma once
/// MCAP (the public MCAP format specification, major version 0) writer and reader.
///
/// File layout written by McapWriter:
///   Magic, Header, { Schema | Channel | Chunk{Message...} MessageIndex... }..., DataEnd,
///   Summary { Schema..., Channel..., Statistics, ChunkIndex... }, SummaryOffset..., Footer, Magic.
/// Schema and Channel records sit in the data section before the first chunk that uses them,
/// and every chunk is written whole (record + its message indexes) in one piece, so a file
/// whose writer was killed is a valid prefix up to its last complete chunk: McapReader reads
/// it (Status::truncated) and `repair_mcap` writes it again with a summary.
///
/// No file I/O here: the writer writes to a ByteSink, the reader reads a byte span.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace antiswing::recording {

/// Any structural problem of an MCAP file (truncated in a way that cannot be read, bad CRC,
/// record out of bounds, unknown compression...). The message names the byte offset.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Compression { kNone, kZstd, kLz4 };
/// "", "zstd" or "lz4" (the MCAP compression strings).
const char* compression_name(Compression c);
/// Inverse of compression_name; throws McapError for an unknown string.
Compression compression_from_name(const std::string& name);

/// CRC-32 (ISO-HDLC, as MCAP and zlib use), continued from `crc` (0 to start).
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

/// Where the writer's bytes go (a file in the node, a vector in tests).
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
  /// Makes everything written so far durable enough to survive the process (called after
  /// every chunk).
  virtual void flush() = 0;
};

/// A ByteSink into a vector (tests, repair in memory).
class VectorSink final : public ByteSink {
 public:
  void write(std::span<const std::uint8_t> bytes) override { data.insert(data.end(), bytes.begin(), bytes.end()); }
  void flush() override {}
  std::vector<std::uint8_t> data;
};

struct McapSchema {
  std::uint16_t id = 0;
  std::string name;      // e.g. "antiswing::msg::VehicleState"
  std::string encoding;  // "omgidl"
  std::string data;      // the IDL text
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr"
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      // ns
  std::uint64_t publish_time = 0;  // ns
  std::vector<std::uint8_t> data;
};

struct McapWriterOptions {
  Compression compression = Compression::kZstd;
  /// A chunk is closed when its uncompressed records reach this many bytes.
  std::size_t chunk_size = 256 * 1024;
  std::string profile;  // "" (no well-known profile)
  std::string library = "antiswing-recording";
};

/// Writes one MCAP file. Not thread-safe. finish() must be called for a complete file; a
/// writer destroyed without finish() leaves a truncated-but-readable file.
class McapWriter {
 public:
  /// Writes the magic and the Header record.
  McapWriter(ByteSink& sink, McapWriterOptions options);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Adds a schema (written at once); returns its id (1, 2, ... unless `id` is given).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data,
                           std::uint16_t id = 0);
  /// Adds a channel (written at once); returns its id (0, 1, ... unless `id` is given).
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {},
                            std::optional<std::uint16_t> id = std::nullopt);
  /// Appends a message to the open chunk (closes the chunk when it is full). Throws
  /// std::invalid_argument for an unknown channel.
  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                     std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  /// Closes the open chunk now (if it has messages): the recorder calls this periodically
  /// so that a kill loses at most one period.
  void flush_chunk();
  /// Closes the chunk and writes DataEnd, the summary, the summary offsets and the footer.
  void finish();

  std::uint64_t message_count() const { return message_count_; }
  std::uint32_t chunk_count() const { return chunk_count_; }
  std::uint64_t bytes_written() const { return offset_; }

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_time, end_time, chunk_offset, chunk_length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, compressed_size, uncompressed_size;
  };
  void emit(std::span<const std::uint8_t> bytes);

  ByteSink& sink_;
  McapWriterOptions options_;
  std::uint64_t offset_ = 0;
  std::vector<McapSchema> schemas_;
  std::vector<McapChannel> channels_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0;
  std::uint32_t chunk_count_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;
  // the open chunk
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<ChunkIndexEntry> chunk_indexes_;
  bool finished_ = false;
};

/// What McapReader found.
struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct McapContents {
  std::string profile, library;
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  std::vector<McapMessage> messages;  // in file order
  std::uint32_t chunk_count = 0;
  std::map<std::string, std::uint64_t> compression_chunks;  // compression -> chunks
  /// The file had a valid footer and summary, and the summary agrees with the data.
  bool has_summary = false;
  std::optional<McapStatistics> statistics;  // from the summary
  /// The file ends early (no DataEnd/footer, or a record cut short): what was read is the
  /// complete records before `truncated_at` (byte offset).
  bool truncated = false;
  std::uint64_t truncated_at = 0;
  std::string truncation_reason;
};

/// Reads a whole MCAP file from memory: every record is checked (bounds, chunk CRC and
/// sizes, message channel known, schema known, summary CRC, summary statistics and chunk
/// indexes equal to what the data section holds). A file cut short is not an error: the
/// complete records are returned with `truncated` set. Everything else throws McapError
/// with the byte offset. Never reads out of bounds; refuses chunks that claim more than
/// `max_chunk_bytes` uncompressed.
McapContents read_mcap(std::span<const std::uint8_t> file, std::size_t max_chunk_bytes = 256u << 20);

/// Writes the readable part of `file` again as a complete MCAP file (same schemas, channels
/// with their ids, messages; fresh chunks with `compression`, summary, footer).
std::vector<std::uint8_t> repair_mcap(std::span<const std::uint8_t> file, Compression compression);

}  // namespace antiswing::recording
