#include "antiswing/recording/recording_node.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "antiswing/bus/dds_profiles.hpp"

namespace antiswing::recording {

void visit_config(config::Visitor& v, RecordingConfig& c) {
  using config::field;
  field(v, "rate_hz", c.rate_hz,
        {.unit = "Hz",
         .min = 10.0,
         .max = 5000.0,
         .description = "loop rate: samples are taken and stamped (log time) per tick"});
  field(v, "chunk_period_s", c.chunk_period_s,
        {.unit = "s",
         .min = 0.01,
         .max = 60.0,
         .description = "an open chunk is written at least this often (a kill loses at most this much)"});
  field(v, "chunk_size_kib", c.chunk_size_kib,
        {.unit = "KiB",
         .min = 1.0,
         .max = 65536.0,
         .description = "a chunk is written when its records reach this size"});
  v.choice("compression", c.compression, {"zstd", "lz4", "none"}, "chunk compression");
  field(v, "reader_depth", c.reader_depth,
        {.unit = "samples",
         .min = 1,
         .max = 10000,
         .description = "history of each topic reader (samples kept between two ticks)"});
  field(v, "fsync", c.fsync, "fdatasync after every chunk (survives power loss, not only a killed process)");
  field(
      v, "view_port", c.view_port,
      {.unit = "", .min = 0, .max = 65535, .description = "TCP port of the live view on 127.0.0.1 (0: any free port)"});
  field(v, "view_client_publish", c.view_client_publish, "live view accepts client publishes on sim/command");
}

const std::string& IdlCatalog::idl_for(const std::string& type_name) {
  const auto it = cache_.find(type_name);
  if (it != cache_.end()) return it->second;
  const auto load = [&](const std::string& name) -> std::optional<std::string> {
    std::ifstream in(dir_ / name);
    if (!in) return std::nullopt;
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  std::string text = resolve_idl_includes(idl_file_for_type(type_name), load);
  const IdlSchema schema = IdlSchema::parse(text);
  if (!schema.find(type_name)) throw IdlError(idl_file_for_type(type_name) + " does not define " + type_name);
  return cache_.emplace(type_name, std::move(text)).first->second;
}

std::filesystem::path find_idl_dir(const std::string& flag) {
  namespace fs = std::filesystem;
  if (!flag.empty()) {
    if (!fs::is_directory(flag)) throw std::runtime_error("--idl-dir " + flag + " is not a directory");
    return flag;
  }
  if (const fs::path repo = bus::config_root(); !repo.empty() && fs::exists(repo / "idl" / "vehicle_state.idl")) {
    return repo / "idl";
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path share = exe.parent_path().parent_path() / "share" / "antiswing" / "idl";
    if (fs::exists(share / "vehicle_state.idl")) return share;
  }
  throw std::runtime_error("cannot find the idl/ directory (give --idl-dir)");
}

FileSink::FileSink(const std::filesystem::path& path, bool fsync) : fsync_(fsync) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
}

FileSink::~FileSink() {
  if (fd_ >= 0) ::close(fd_);
}

void FileSink::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("write to the recording failed: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

void FileSink::flush() {
  if (fsync_) ::fdatasync(fd_);
}

std::vector<std::uint8_t> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

RecorderNode::RecorderNode(CdrSource& source, McapWriter& writer, IdlCatalog& idl, const RecordingConfig& cfg)
    : source_(source), writer_(writer), chunk_period_ns_(static_cast<std::int64_t>(cfg.chunk_period_s * 1e9)) {
  for (const auto& t : source_.topics()) {
    const std::string type(t.type_name);
    const std::string& text = idl.idl_for(type);
    const std::uint16_t schema = writer_.add_schema(type, "omgidl", text);
    channel_.push_back(writer_.add_channel(schema, std::string(t.name), "cdr"));
    schema_.push_back(IdlSchema::parse(text));
    type_.push_back(type);
  }
  sequence_.assign(channel_.size(), 0);
  counters_.assign(channel_.size(), {});
}

void RecorderNode::step(std::int64_t t_ns) {
  if (last_flush_ns_ < 0) last_flush_ns_ = t_ns;
  source_.poll([&](std::size_t i, std::span<const std::uint8_t> cdr) {
    auto publish_time = static_cast<std::uint64_t>(t_ns);
    try {
      const CdrSample s = decode_cdr(schema_[i], type_[i], cdr);
      if (const CdrValue* ts = s.get("timestamp_sample")) publish_time = ts->u64;
    } catch (const CdrError&) {
      ++counters_[i].undecodable;
    }
    writer_.write_message(channel_[i], sequence_[i]++, static_cast<std::uint64_t>(t_ns), publish_time, cdr);
    ++counters_[i].messages;
    counters_[i].bytes += cdr.size();
  });
  if (t_ns - last_flush_ns_ >= chunk_period_ns_) {
    writer_.flush_chunk();
    last_flush_ns_ = t_ns;
  }
}

void RecorderNode::finish(std::int64_t t_ns) {
  step(t_ns);
  writer_.finish();
}

std::uint64_t RecorderNode::total_messages() const {
  std::uint64_t n = 0;
  for (const auto& c : counters_) n += c.messages;
  return n;
}

LiveViewNode::LiveViewNode(CdrSource& source, FoxgloveOutbox& outbox, IdlCatalog& idl, const RecordingConfig& cfg,
                           CdrSink* client_publish_sink)
    : source_(source),
      server_(outbox,
              FoxgloveServerOptions{"antiswing-view", cfg.view_client_publish && client_publish_sink
                                                          ? std::set<std::string>{"sim/command"}
                                                          : std::set<std::string>{}},
              [client_publish_sink](const std::string& topic,
                                    std::span<const std::uint8_t> cdr) -> std::optional<std::string> {
                if (!client_publish_sink) return std::string("client publish disabled");
                return client_publish_sink->write(topic, cdr);
              }) {
  for (const auto& t : source_.topics()) {
    const std::string type(t.type_name);
    channel_.push_back(server_.add_channel(std::string(t.name), type, idl.idl_for(type)));
  }
}

void LiveViewNode::step(std::int64_t t_ns) {
  source_.poll([&](std::size_t i, std::span<const std::uint8_t> cdr) {
    server_.publish(channel_[i], static_cast<std::uint64_t>(t_ns), cdr);
  });
}

std::string format_info(const std::string& file_name, std::uint64_t file_size, const McapContents& c) {
  std::ostringstream os;
  std::uint64_t start = 0, end = 0;
  if (!c.messages.empty()) {
    start = c.messages.front().log_time;
    end = start;
    for (const auto& m : c.messages) {
      start = std::min(start, m.log_time);
      end = std::max(end, m.log_time);
    }
  }
  const double duration = static_cast<double>(end - start) * 1e-9;
  char line[512];
  os << "file:        " << file_name << " (" << file_size << " bytes)\n";
  os << "library:     " << c.library << "\n";
  os << "profile:     " << (c.profile.empty() ? "(none)" : c.profile) << "\n";
  os << "messages:    " << c.messages.size() << "\n";
  std::snprintf(line, sizeof line, "duration:    %.3f s\n", duration);
  os << line;
  std::snprintf(line, sizeof line, "start:       %.9f\nend:         %.9f\n", static_cast<double>(start) * 1e-9,
                static_cast<double>(end) * 1e-9);
  os << line;
  if (!c.messages.empty()) {
    std::uint64_t p0 = c.messages.front().publish_time, p1 = p0;
    for (const auto& m : c.messages) {
      p0 = std::min(p0, m.publish_time);
      p1 = std::max(p1, m.publish_time);
    }
    std::snprintf(line, sizeof line, "publish span: %.3f s (timestamp_sample)\n", static_cast<double>(p1 - p0) * 1e-9);
    os << line;
  }
  os << "chunks:      " << c.chunk_count;
  if (!c.compression_chunks.empty()) {
    os << " (";
    bool first = true;
    for (const auto& [k, n] : c.compression_chunks) {
      os << (first ? "" : ", ") << (k.empty() ? "none" : k) << ": " << n;
      first = false;
    }
    os << ")";
  }
  os << "\n";
  os << "summary:     " << (c.has_summary ? "yes (statistics and chunk indexes match the data)" : "no") << "\n";
  os << "channels:\n";
  std::map<std::uint16_t, std::uint64_t> counts;
  for (const auto& m : c.messages) ++counts[m.channel_id];
  std::size_t width = 0;
  for (const auto& [id, ch] : c.channels) width = std::max(width, ch.topic.size());
  for (const auto& [id, ch] : c.channels) {
    const std::uint64_t n = counts.contains(id) ? counts[id] : 0;
    const double rate = duration > 0 ? static_cast<double>(n) / duration : 0.0;
    const auto s = c.schemas.find(ch.schema_id);
    const std::string schema = s == c.schemas.end() ? "(no schema)" : s->second.name + " [" + s->second.encoding + "]";
    const std::string tag = "(" + std::to_string(id) + ")";
    std::snprintf(line, sizeof line, "  %-5s %-*s %8llu msgs (%.2f Hz) : %s [%s]\n", tag.c_str(),
                  static_cast<int>(width), ch.topic.c_str(), static_cast<unsigned long long>(n), rate, schema.c_str(),
                  ch.message_encoding.c_str());
    os << line;
  }
  os << "schemas:     " << c.schemas.size() << "\n";
  if (c.truncated) {
    os << "WARNING: truncated at byte " << c.truncated_at << ": " << c.truncation_reason
       << "; the complete records before it are shown (antiswing-record repair rewrites the summary)\n";
  }
  return os.str();
}

}  // namespace antiswing::recording
