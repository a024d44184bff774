#pragma once
/// antiswing-record's nodes (docs/recording.md): the recorder (samples of a CdrSource ->
/// MCAP file) and the live view (samples -> Foxglove WebSocket clients, client publishes ->
/// a CdrSink). Both take their ports and config and do their work in step(t_ns); they own no
/// thread, socket or clock: main.cpp wires Cyclone DDS, the wall clock, the file and the
/// WebSocket transport.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "antiswing/config/schema.hpp"
#include "antiswing/recording/cdr_port.hpp"
#include "antiswing/recording/foxglove_protocol.hpp"
#include "antiswing/recording/idl.hpp"
#include "antiswing/recording/mcap.hpp"

namespace antiswing::recording {

/// config/recording.yaml.
struct RecordingConfig {
  double rate_hz = 500.0;            // Hz, loop rate: samples are taken and stamped (log time) per tick
  double chunk_period_s = 0.5;       // s, an open chunk is written at least this often
  double chunk_size_kib = 512.0;     // KiB, a chunk is written when its records reach this size
  std::string compression = "zstd";  // zstd | lz4 | none
  int reader_depth = 64;             // samples of history per topic reader
  bool fsync = false;                // fdatasync after every chunk (power-loss safety)
  int view_port = 8765;              // TCP port of the live view on 127.0.0.1 (0: any free port)
  bool view_client_publish = false;  // live view accepts client publishes on sim/command
};
void visit_config(config::Visitor& v, RecordingConfig& c);

/// The resolved IDL (includes inlined) of each type, loaded from a directory of .idl files.
class IdlCatalog {
 public:
  explicit IdlCatalog(std::filesystem::path dir) : dir_(std::move(dir)) {}
  /// Resolved IDL text of the type (file idl_file_for_type(type)). Throws IdlError.
  const std::string& idl_for(const std::string& type_name);
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::map<std::string, std::string> cache_;
};

/// The idl/ directory: `flag` if given, else <repo>/idl found from the DDS profile lookup,
/// else <exe>/../share/antiswing/idl. Throws std::runtime_error if none exists.
std::filesystem::path find_idl_dir(const std::string& flag);

/// A ByteSink on a file descriptor (unbuffered: every chunk reaches the kernel whole).
class FileSink final : public ByteSink {
 public:
  /// Creates/truncates `path`; throws std::runtime_error with the reason.
  FileSink(const std::filesystem::path& path, bool fsync);
  ~FileSink() override;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  void write(std::span<const std::uint8_t> bytes) override;
  void flush() override;

 private:
  int fd_;
  bool fsync_;
};

/// Reads a whole file; throws std::runtime_error with the reason.
std::vector<std::uint8_t> read_file(const std::filesystem::path& path);

struct TopicCounters {
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
  std::uint64_t undecodable = 0;  // recorded, but not decodable with the schema (publish time = log time)
};

/// Writes every sample of `source` as an MCAP message: channel = topic (schema: the type's
/// resolved IDL, encoding omgidl; message encoding cdr), log time = t_ns of the step that
/// took it, publish time = the sample's timestamp_sample, sequence = per-channel counter.
class RecorderNode {
 public:
  RecorderNode(CdrSource& source, McapWriter& writer, IdlCatalog& idl, const RecordingConfig& cfg);
  void step(std::int64_t t_ns);
  /// Takes what is left and finishes the file (summary, footer).
  void finish(std::int64_t t_ns);
  const std::vector<TopicCounters>& counters() const { return counters_; }
  std::uint64_t total_messages() const;

 private:
  CdrSource& source_;
  McapWriter& writer_;
  std::int64_t chunk_period_ns_;
  std::int64_t last_flush_ns_ = -1;
  std::vector<std::uint16_t> channel_;
  std::vector<IdlSchema> schema_;
  std::vector<std::string> type_;
  std::vector<std::uint32_t> sequence_;
  std::vector<TopicCounters> counters_;
};

/// Streams every sample of `source` to the subscribed Foxglove clients (timestamp = t_ns of
/// the step), and hands accepted client publishes to `sink` (when given and enabled).
class LiveViewNode {
 public:
  /// `outbox` is the WebSocket transport; the node's server() must be given to it as its
  /// WsEvents before the first step.
  LiveViewNode(CdrSource& source, FoxgloveOutbox& outbox, IdlCatalog& idl, const RecordingConfig& cfg,
               CdrSink* client_publish_sink);
  void step(std::int64_t t_ns);
  FoxgloveServer& server() { return server_; }

 private:
  CdrSource& source_;
  FoxgloveServer server_;
  std::vector<std::uint32_t> channel_;
};

/// `mcap info`-like text: file, library, messages, chunks, compression, duration, start/end,
/// one line per channel (id, topic, count, rate, schema), and a note if truncated.
std::string format_info(const std::string& file_name, std::uint64_t file_size, const McapContents& c);

}  // namespace antiswing::recording
