#include "antiswing/recording/mcap.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>

namespace antiswing::recording {
namespace {

constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// ---------------------------------------------------------------- little-endian building
class Buf {
 public:
  void u8(std::uint8_t v) { b_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b_.insert(b_.end(), s.begin(), s.end());
  }
  void bytes(std::span<const std::uint8_t> s) { b_.insert(b_.end(), s.begin(), s.end()); }
  void set_u32(std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  std::size_t size() const { return b_.size(); }
  std::vector<std::uint8_t>& data() { return b_; }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t> b_;
};

/// opcode + u64 length + content.
std::vector<std::uint8_t> record(std::uint8_t op, Buf& content) {
  Buf r;
  r.u8(op);
  r.u64(content.size());
  r.bytes(content.data());
  return std::move(r.data());
}

std::vector<std::uint8_t> schema_record(const McapSchema& s) {
  Buf c;
  c.u16(s.id);
  c.str(s.name);
  c.str(s.encoding);
  c.u32(static_cast<std::uint32_t>(s.data.size()));
  c.bytes({reinterpret_cast<const std::uint8_t*>(s.data.data()), s.data.size()});
  return record(kSchema, c);
}

std::vector<std::uint8_t> channel_record(const McapChannel& ch) {
  Buf c;
  c.u16(ch.id);
  c.u16(ch.schema_id);
  c.str(ch.topic);
  c.str(ch.message_encoding);
  Buf m;
  for (const auto& [k, v] : ch.metadata) {
    m.str(k);
    m.str(v);
  }
  c.u32(static_cast<std::uint32_t>(m.size()));
  c.bytes(m.data());
  return record(kChannel, c);
}

std::vector<std::uint8_t> compress(Compression c, std::span<const std::uint8_t> in) {
  std::vector<std::uint8_t> out;
  if (c == Compression::kZstd) {
    out.resize(ZSTD_compressBound(in.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    if (ZSTD_isError(n)) throw McapError(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
    out.resize(n);
  } else if (c == Compression::kLz4) {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = in.size();
    out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
    if (LZ4F_isError(n)) throw McapError(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
    out.resize(n);
  } else {
    out.assign(in.begin(), in.end());
  }
  return out;
}

std::vector<std::uint8_t> decompress(const std::string& compression, std::span<const std::uint8_t> in,
                                     std::uint64_t uncompressed_size, std::uint64_t at) {
  const std::string where = " (chunk at byte " + std::to_string(at) + ")";
  // Check the claimed size against the compressed data before allocating it.
  if (compression.empty() && in.size() != uncompressed_size)
    throw McapError("uncompressed chunk size mismatch" + where);
  if (compression == "zstd") {
    const unsigned long long fcs = ZSTD_getFrameContentSize(in.data(), in.size());
    if (fcs == ZSTD_CONTENTSIZE_ERROR) throw McapError("zstd: not a zstd frame" + where);
    if (fcs != ZSTD_CONTENTSIZE_UNKNOWN && fcs != uncompressed_size) {
      throw McapError("zstd frame holds " + std::to_string(fcs) + " bytes, chunk claims " +
                      std::to_string(uncompressed_size) + where);
    }
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(uncompressed_size));
  if (compression.empty()) {
    if (in.size() != uncompressed_size) throw McapError("uncompressed chunk size mismatch" + where);
    std::copy(in.begin(), in.end(), out.begin());
  } else if (compression == "zstd") {
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n)) throw McapError(std::string("zstd: ") + ZSTD_getErrorName(n) + where);
    if (n != uncompressed_size) throw McapError("zstd chunk decompresses to the wrong size" + where);
  } else if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw McapError("lz4: no context");
    std::size_t in_pos = 0, out_pos = 0;
    std::size_t ret = 1;
    while (ret != 0 && in_pos < in.size()) {
      std::size_t src = in.size() - in_pos, dst = out.size() - out_pos;
      ret = LZ4F_decompress(ctx, out.data() + out_pos, &dst, in.data() + in_pos, &src, nullptr);
      if (LZ4F_isError(ret)) {
        std::string e = "lz4: ";
        e += LZ4F_getErrorName(ret);
        LZ4F_freeDecompressionContext(ctx);
        throw McapError(e + where);
      }
      if (src == 0 && dst == 0) break;
      in_pos += src;
      out_pos += dst;
    }
    LZ4F_freeDecompressionContext(ctx);
    if (ret != 0 || out_pos != uncompressed_size) throw McapError("lz4 chunk incomplete or of the wrong size" + where);
  } else {
    throw McapError("unknown chunk compression '" + compression + "'" + where);
  }
  return out;
}

// ---------------------------------------------------------------- bounds-checked parsing
class Cursor {
 public:
  Cursor(std::span<const std::uint8_t> b, std::uint64_t base) : b_(b), base_(base) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str() {
    const std::uint32_t n = u32();
    const auto s = take(n);
    return {reinterpret_cast<const char*>(s.data()), s.size()};
  }
  std::span<const std::uint8_t> take(std::uint64_t n) {
    need(n);
    const auto s = b_.subspan(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  std::span<const std::uint8_t> rest() { return take(b_.size() - pos_); }
  std::size_t remaining() const { return b_.size() - pos_; }
  std::uint64_t offset() const { return base_ + pos_; }

 private:
  void need(std::uint64_t n) const {
    if (n > b_.size() - pos_) {
      throw McapError("field of " + std::to_string(n) + " bytes overruns its record at byte " +
                      std::to_string(offset()));
    }
  }
  std::uint64_t le(int n) {
    need(static_cast<std::uint64_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b_[pos_ + static_cast<std::size_t>(i)]) << (8 * i);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  std::span<const std::uint8_t> b_;
  std::uint64_t base_;
  std::size_t pos_ = 0;
};

McapSchema parse_schema(Cursor c) {
  McapSchema s;
  s.id = c.u16();
  s.name = c.str();
  s.encoding = c.str();
  const std::uint32_t n = c.u32();
  const auto d = c.take(n);
  s.data.assign(reinterpret_cast<const char*>(d.data()), d.size());
  if (s.id == 0) throw McapError("schema id 0 is reserved (byte " + std::to_string(c.offset()) + ")");
  return s;
}

McapChannel parse_channel(Cursor c) {
  McapChannel ch;
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.str();
  ch.message_encoding = c.str();
  const std::uint32_t n = c.u32();
  Cursor m(c.take(n), c.offset());
  while (m.remaining() > 0) {
    std::string k = m.str();
    ch.metadata[k] = m.str();
  }
  return ch;
}

McapMessage parse_message(Cursor c) {
  McapMessage m;
  m.channel_id = c.u16();
  m.sequence = c.u32();
  m.log_time = c.u64();
  m.publish_time = c.u64();
  const auto d = c.rest();
  m.data.assign(d.begin(), d.end());
  return m;
}

struct RawRecord {
  std::uint8_t op;
  std::uint64_t offset;  // of the opcode
  std::span<const std::uint8_t> content;
};

/// Next record at `pos` of `b`, or nullopt if the bytes end before the record does.
std::optional<RawRecord> next_record(std::span<const std::uint8_t> b, std::uint64_t pos, std::uint64_t base) {
  if (b.size() < pos || b.size() - pos < 9) return std::nullopt;
  Cursor c(b.subspan(static_cast<std::size_t>(pos)), base + pos);
  RawRecord r{c.u8(), base + pos, {}};
  const std::uint64_t len = c.u64();
  if (len > c.remaining()) return std::nullopt;
  r.content = c.take(len);
  return r;
}

std::string at(std::uint64_t offset) { return " at byte " + std::to_string(offset); }

void check_magic(std::span<const std::uint8_t> b, std::uint64_t pos, const char* which) {
  if (b.size() < pos + kMagic.size() ||
      !std::equal(kMagic.begin(), kMagic.end(), b.begin() + static_cast<std::ptrdiff_t>(pos))) {
    throw McapError(std::string("not an MCAP file: ") + which + " magic bytes missing" + at(pos));
  }
}

}  // namespace

// ---------------------------------------------------------------- crc32
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  static const auto kTable = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (const std::uint8_t b : bytes) crc = kTable[(crc ^ b) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

const char* compression_name(Compression c) {
  switch (c) {
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
    case Compression::kNone: break;
  }
  return "";
}

Compression compression_from_name(const std::string& name) {
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  if (name.empty() || name == "none") return Compression::kNone;
  throw McapError("unknown compression '" + name + "' (zstd, lz4 or none)");
}

// ---------------------------------------------------------------- writer
McapWriter::McapWriter(ByteSink& sink, McapWriterOptions options) : sink_(sink), options_(std::move(options)) {
  emit(kMagic);
  Buf h;
  h.str(options_.profile);
  h.str(options_.library);
  emit(record(kHeader, h));
  sink_.flush();
}

void McapWriter::emit(std::span<const std::uint8_t> bytes) {
  sink_.write(bytes);
  offset_ += bytes.size();
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data,
                                     std::uint16_t id) {
  if (id == 0) {
    id = 1;
    for (const auto& s : schemas_) id = std::max<std::uint16_t>(id, static_cast<std::uint16_t>(s.id + 1));
  }
  McapSchema s{id, name, encoding, data};
  emit(schema_record(s));
  schemas_.push_back(std::move(s));
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata,
                                      std::optional<std::uint16_t> id) {
  std::uint16_t cid = 0;
  if (id) {
    cid = *id;
  } else {
    for (const auto& c : channels_) cid = std::max<std::uint16_t>(cid, static_cast<std::uint16_t>(c.id + 1));
  }
  McapChannel ch{cid, schema_id, topic, message_encoding, metadata};
  emit(channel_record(ch));
  channels_.push_back(std::move(ch));
  channel_counts_.try_emplace(cid, 0);
  return cid;
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                               std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  if (finished_) throw std::logic_error("McapWriter: write after finish");
  if (!channel_counts_.contains(channel_id)) throw std::invalid_argument("McapWriter: unknown channel");
  Buf m;
  m.u16(channel_id);
  m.u32(sequence);
  m.u64(log_time_ns);
  m.u64(publish_time_ns);
  m.bytes(data);
  const auto rec = record(kMessage, m);
  if (chunk_index_.empty()) {
    chunk_start_ = log_time_ns;
    chunk_end_ = log_time_ns;
  }
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());
  chunk_start_ = std::min(chunk_start_, log_time_ns);
  chunk_end_ = std::max(chunk_end_, log_time_ns);
  if (message_count_ == 0) {
    start_time_ = log_time_ns;
    end_time_ = log_time_ns;
  }
  start_time_ = std::min(start_time_, log_time_ns);
  end_time_ = std::max(end_time_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_index_.empty()) return;
  const auto compressed = compress(options_.compression, chunk_);
  Buf c;
  c.u64(chunk_start_);
  c.u64(chunk_end_);
  c.u64(chunk_.size());
  c.u32(crc32(chunk_));
  c.str(compression_name(options_.compression));
  c.u64(compressed.size());
  c.bytes(compressed);
  auto out = record(kChunk, c);

  ChunkIndexEntry e{chunk_start_, chunk_end_, offset_, out.size(), {}, 0, compressed.size(), chunk_.size()};
  std::uint64_t pos = offset_ + out.size();
  for (auto& [channel, entries] : chunk_index_) {
    // Message index entries are sorted by log time (stable: file order among equal times).
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    Buf mi;
    mi.u16(channel);
    mi.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      mi.u64(t);
      mi.u64(off);
    }
    const auto r = record(kMessageIndex, mi);
    e.index_offsets[channel] = pos;
    pos += r.size();
    e.index_length += r.size();
    out.insert(out.end(), r.begin(), r.end());
  }
  emit(out);  // chunk and its indexes in one write
  sink_.flush();
  chunk_indexes_.push_back(std::move(e));
  ++chunk_count_;
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::finish() {
  if (finished_) return;
  flush_chunk();
  Buf de;
  de.u32(0);  // data section CRC not computed (0 = not available, allowed by the spec)
  emit(record(kDataEnd, de));

  const std::uint64_t summary_start = offset_;
  Buf summary;
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, const std::vector<std::vector<std::uint8_t>>& recs) {
    if (recs.empty()) return;
    Group g{op, summary_start + summary.size(), 0};
    for (const auto& r : recs) summary.bytes(r);
    g.length = summary_start + summary.size() - g.start;
    groups.push_back(g);
  };
  std::vector<std::vector<std::uint8_t>> recs;
  for (const auto& s : schemas_) recs.push_back(schema_record(s));
  group(kSchema, recs);
  recs.clear();
  for (const auto& c : channels_) recs.push_back(channel_record(c));
  group(kChannel, recs);
  recs.clear();
  {
    Buf st;
    st.u64(message_count_);
    st.u16(static_cast<std::uint16_t>(schemas_.size()));
    st.u32(static_cast<std::uint32_t>(channels_.size()));
    st.u32(0);  // attachments
    st.u32(0);  // metadata
    st.u32(chunk_count_);
    st.u64(start_time_);
    st.u64(end_time_);
    Buf m;
    for (const auto& [ch, n] : channel_counts_) {
      m.u16(ch);
      m.u64(n);
    }
    st.u32(static_cast<std::uint32_t>(m.size()));
    st.bytes(m.data());
    recs.push_back(record(kStatistics, st));
  }
  group(kStatistics, recs);
  recs.clear();
  for (const auto& e : chunk_indexes_) {
    Buf ci;
    ci.u64(e.start_time);
    ci.u64(e.end_time);
    ci.u64(e.chunk_offset);
    ci.u64(e.chunk_length);
    Buf m;
    for (const auto& [ch, off] : e.index_offsets) {
      m.u16(ch);
      m.u64(off);
    }
    ci.u32(static_cast<std::uint32_t>(m.size()));
    ci.bytes(m.data());
    ci.u64(e.index_length);
    ci.str(compression_name(options_.compression));
    ci.u64(e.compressed_size);
    ci.u64(e.uncompressed_size);
    recs.push_back(record(kChunkIndex, ci));
  }
  group(kChunkIndex, recs);

  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& g : groups) {
    Buf so;
    so.u8(g.op);
    so.u64(g.start);
    so.u64(g.length);
    summary.bytes(record(kSummaryOffset, so));
  }
  Buf footer;
  footer.u8(kFooter);
  footer.u64(8 + 8 + 4);
  footer.u64(summary_start);
  footer.u64(summary_offset_start);
  std::uint32_t crc = crc32(summary.data());
  crc = crc32(footer.data(), crc);
  footer.u32(crc);
  emit(summary.data());
  emit(footer.data());
  emit(kMagic);
  sink_.flush();
  finished_ = true;
}

// ---------------------------------------------------------------- reader
McapContents read_mcap(std::span<const std::uint8_t> file, std::size_t max_chunk_bytes) {
  McapContents out;
  check_magic(file, 0, "leading");
  std::uint64_t pos = kMagic.size();

  auto truncate = [&](std::uint64_t where, const std::string& why) {
    out.truncated = true;
    out.truncated_at = where;
    out.truncation_reason = why;
  };

  const auto header = next_record(file, pos, 0);
  if (!header) {
    truncate(pos, "file ends inside the Header record");
    return out;
  }
  if (header->op != kHeader) throw McapError("first record is not a Header" + at(pos));
  {
    Cursor c(header->content, header->offset + 9);
    out.profile = c.str();
    out.library = c.str();
  }
  pos += 9 + header->content.size();

  struct SeenChunk {
    std::uint64_t offset, length, start, end, compressed, uncompressed;
    std::string compression;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length = 0;
  };
  std::vector<SeenChunk> chunks;
  std::map<std::uint16_t, std::uint64_t> counts;
  std::uint64_t start_time = std::numeric_limits<std::uint64_t>::max(), end_time = 0;

  auto add_schema = [&](McapSchema s, std::uint64_t off) {
    const auto it = out.schemas.find(s.id);
    if (it != out.schemas.end() && (it->second.name != s.name || it->second.data != s.data)) {
      throw McapError("schema " + std::to_string(s.id) + " redefined differently" + at(off));
    }
    out.schemas[s.id] = std::move(s);
  };
  auto add_channel = [&](McapChannel ch, std::uint64_t off) {
    if (ch.schema_id != 0 && !out.schemas.contains(ch.schema_id)) {
      throw McapError("channel " + std::to_string(ch.id) + " names unknown schema " + std::to_string(ch.schema_id) +
                      at(off));
    }
    const auto it = out.channels.find(ch.id);
    if (it != out.channels.end() && (it->second.topic != ch.topic || it->second.schema_id != ch.schema_id)) {
      throw McapError("channel " + std::to_string(ch.id) + " redefined differently" + at(off));
    }
    out.channels[ch.id] = std::move(ch);
  };
  auto add_message = [&](McapMessage m, std::uint64_t off) {
    if (!out.channels.contains(m.channel_id)) {
      throw McapError("message on unknown channel " + std::to_string(m.channel_id) + at(off));
    }
    ++counts[m.channel_id];
    start_time = std::min(start_time, m.log_time);
    end_time = std::max(end_time, m.log_time);
    out.messages.push_back(std::move(m));
  };

  bool data_end = false;
  std::size_t last_chunk_messages = 0;
  constexpr std::size_t kNoChunk = std::numeric_limits<std::size_t>::max();
  std::size_t open_chunk = kNoChunk;  // index in `chunks` whose message indexes may follow
  while (!data_end) {
    const auto r = next_record(file, pos, 0);
    if (!r) {
      truncate(pos, pos >= file.size() ? "file ends without DataEnd and footer"
                                       : "file ends inside a record (writer stopped mid-write)");
      break;
    }
    Cursor c(r->content, r->offset + 9);
    switch (r->op) {
      case kSchema: add_schema(parse_schema(c), r->offset); break;
      case kChannel: add_channel(parse_channel(c), r->offset); break;
      case kMessage: add_message(parse_message(c), r->offset); break;
      case kChunk: {
        SeenChunk ch{r->offset, 9 + r->content.size(), c.u64(), c.u64(), 0, c.u64(), {}, {}, 0};
        const std::uint32_t crc = c.u32();
        ch.compression = c.str();
        const std::uint64_t n = c.u64();
        const auto payload = c.take(n);
        ch.compressed = n;
        if (c.remaining() != 0) throw McapError("chunk has trailing bytes" + at(r->offset));
        if (ch.uncompressed > max_chunk_bytes) {
          throw McapError("chunk claims " + std::to_string(ch.uncompressed) + " uncompressed bytes (limit " +
                          std::to_string(max_chunk_bytes) + ")" + at(r->offset));
        }
        const auto records = decompress(ch.compression, payload, ch.uncompressed, r->offset);
        if (crc != 0 && crc32(records) != crc) throw McapError("chunk CRC mismatch" + at(r->offset));
        std::uint64_t p = 0;
        last_chunk_messages = 0;
        while (p < records.size()) {
          const auto in = next_record(records, p, 0);
          if (!in) throw McapError("record cut short inside the chunk" + at(r->offset));
          Cursor ic(in->content, 0);
          switch (in->op) {
            case kSchema: add_schema(parse_schema(ic), r->offset); break;
            case kChannel: add_channel(parse_channel(ic), r->offset); break;
            case kMessage: {
              auto m = parse_message(ic);
              if (m.log_time < ch.start || m.log_time > ch.end) {
                throw McapError("message log time outside the chunk's time range" + at(r->offset));
              }
              add_message(std::move(m), r->offset);
              ++last_chunk_messages;
              break;
            }
            default:
              throw McapError("record opcode " + std::to_string(in->op) + " not allowed in a chunk" + at(r->offset));
          }
          p += 9 + in->content.size();
        }
        ++out.chunk_count;
        ++out.compression_chunks[ch.compression];
        chunks.push_back(std::move(ch));
        open_chunk = chunks.size() - 1;
        break;
      }
      case kMessageIndex: {
        if (open_chunk == kNoChunk) throw McapError("message index without a chunk before it" + at(r->offset));
        const std::uint16_t channel = c.u16();
        const std::uint32_t n = c.u32();
        if (n % 16 != 0) throw McapError("message index array length not a multiple of 16" + at(r->offset));
        c.take(n);
        chunks[open_chunk].index_offsets[channel] = r->offset;
        chunks[open_chunk].index_length += 9 + r->content.size();
        break;
      }
      case kDataEnd: data_end = true; break;
      case kHeader: throw McapError("second Header record" + at(r->offset));
      case kFooter: throw McapError("Footer before DataEnd" + at(r->offset));
      case kAttachment:
      case kMetadata: break;  // allowed, not used by this project
      default:
        if (r->op >= kHeader && r->op <= kDataEnd) {
          throw McapError("record opcode " + std::to_string(r->op) + " not allowed in the data section" +
                          at(r->offset));
        }
        break;  // opcodes beyond the spec's are reserved for extensions: skipped
    }
    if (r->op != kChunk && r->op != kMessageIndex) open_chunk = kNoChunk;
    pos = r->offset + 9 + r->content.size();
  }
  (void)last_chunk_messages;
  if (!data_end) return out;

  // Summary: Footer, then the sections it points to.
  if (file.size() < pos + 9 + 20 + kMagic.size()) {
    truncate(pos, "file ends after DataEnd without a footer");
    return out;
  }
  const std::uint64_t footer_pos = file.size() - kMagic.size() - 29;
  const auto footer = next_record(file, footer_pos, 0);
  if (!std::equal(kMagic.begin(), kMagic.end(), file.end() - static_cast<std::ptrdiff_t>(kMagic.size())) || !footer ||
      footer->op != kFooter || footer->content.size() != 20) {
    // The data section is complete; what follows DataEnd is cut short or damaged.
    truncate(pos, "no footer and trailing magic after DataEnd (summary cut short or damaged)");
    return out;
  }
  Cursor fc(footer->content, footer_pos + 9);
  const std::uint64_t summary_start = fc.u64();
  const std::uint64_t summary_offset_start = fc.u64();
  const std::uint32_t summary_crc = fc.u32();
  if (summary_start == 0) return out;  // a valid file without a summary
  if (summary_start < pos || summary_start > footer_pos ||
      (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer_pos))) {
    throw McapError("footer offsets outside the file (summary_start " + std::to_string(summary_start) + ")");
  }
  if (summary_crc != 0) {
    const auto covered = file.subspan(static_cast<std::size_t>(summary_start),
                                      static_cast<std::size_t>(footer_pos + 9 + 16 - summary_start));
    if (crc32(covered) != summary_crc) throw McapError("summary CRC mismatch" + at(summary_start));
  }
  const std::uint64_t summary_end = summary_offset_start != 0 ? summary_offset_start : footer_pos;
  McapStatistics stats;
  bool have_stats = false;
  std::vector<SeenChunk> indexed;
  std::map<std::uint16_t, McapSchema> sum_schemas;
  std::map<std::uint16_t, McapChannel> sum_channels;
  for (std::uint64_t p = summary_start; p < summary_end;) {
    const auto r = next_record(file.first(static_cast<std::size_t>(summary_end)), p, 0);
    if (!r) throw McapError("summary record cut short" + at(p));
    Cursor c(r->content, r->offset + 9);
    switch (r->op) {
      case kSchema: {
        auto s = parse_schema(c);
        sum_schemas[s.id] = s;
        break;
      }
      case kChannel: {
        auto ch = parse_channel(c);
        sum_channels[ch.id] = ch;
        break;
      }
      case kStatistics: {
        stats.message_count = c.u64();
        stats.schema_count = c.u16();
        stats.channel_count = c.u32();
        c.u32();
        c.u32();
        stats.chunk_count = c.u32();
        stats.message_start_time = c.u64();
        stats.message_end_time = c.u64();
        Cursor m(c.take(c.u32()), c.offset());
        while (m.remaining() > 0) {
          const std::uint16_t ch = m.u16();
          stats.channel_message_counts[ch] = m.u64();
        }
        have_stats = true;
        break;
      }
      case kChunkIndex: {
        SeenChunk ci{};
        ci.start = c.u64();
        ci.end = c.u64();
        ci.offset = c.u64();
        ci.length = c.u64();
        Cursor m(c.take(c.u32()), c.offset());
        while (m.remaining() > 0) {
          const std::uint16_t ch = m.u16();
          ci.index_offsets[ch] = m.u64();
        }
        ci.index_length = c.u64();
        ci.compression = c.str();
        ci.compressed = c.u64();
        ci.uncompressed = c.u64();
        indexed.push_back(std::move(ci));
        break;
      }
      case kAttachmentIndex:
      case kMetadataIndex: break;
      default:
        if (r->op >= kHeader && r->op <= kDataEnd) {
          throw McapError("record opcode " + std::to_string(r->op) + " not allowed in the summary" + at(r->offset));
        }
        break;
    }
    p = r->offset + 9 + r->content.size();
  }
  for (std::uint64_t p = summary_offset_start; summary_offset_start != 0 && p < footer_pos;) {
    const auto r = next_record(file.first(static_cast<std::size_t>(footer_pos)), p, 0);
    if (!r || r->op != kSummaryOffset) throw McapError("bad Summary Offset record" + at(p));
    Cursor c(r->content, r->offset + 9);
    c.u8();
    const std::uint64_t gs = c.u64(), gl = c.u64();
    if (gs < summary_start || gs + gl > summary_end || gl > summary_end)
      throw McapError("summary offset group out of range" + at(p));
    p = r->offset + 9 + r->content.size();
  }

  // The summary must describe the data section exactly.
  for (const auto& [id, s] : sum_schemas) {
    const auto it = out.schemas.find(id);
    if (it == out.schemas.end() || it->second.data != s.data || it->second.name != s.name) {
      throw McapError("summary schema " + std::to_string(id) + " differs from the data section");
    }
  }
  for (const auto& [id, ch] : sum_channels) {
    const auto it = out.channels.find(id);
    if (it == out.channels.end() || it->second.topic != ch.topic) {
      throw McapError("summary channel " + std::to_string(id) + " differs from the data section");
    }
  }
  if (have_stats) {
    if (stats.message_count != out.messages.size() || stats.chunk_count != out.chunk_count) {
      throw McapError("summary statistics (" + std::to_string(stats.message_count) + " messages, " +
                      std::to_string(stats.chunk_count) + " chunks) disagree with the data section (" +
                      std::to_string(out.messages.size()) + ", " + std::to_string(out.chunk_count) + ")");
    }
    for (const auto& [ch, n] : stats.channel_message_counts) {
      const auto it = counts.find(ch);
      if ((it == counts.end() ? 0 : it->second) != n) {
        throw McapError("summary message count of channel " + std::to_string(ch) + " disagrees with the data");
      }
    }
    if (!out.messages.empty() && (stats.message_start_time != start_time || stats.message_end_time != end_time)) {
      throw McapError("summary message time range disagrees with the data");
    }
    out.statistics = stats;
  }
  if (!indexed.empty() || have_stats) {
    if (indexed.size() != chunks.size()) throw McapError("chunk index count disagrees with the chunks in the file");
    for (std::size_t i = 0; i < chunks.size(); ++i) {
      const auto& a = chunks[i];
      const auto& b = indexed[i];
      if (a.offset != b.offset || a.length != b.length || a.start != b.start || a.end != b.end ||
          a.compression != b.compression || a.compressed != b.compressed || a.uncompressed != b.uncompressed ||
          a.index_offsets != b.index_offsets || a.index_length != b.index_length) {
        throw McapError("chunk index " + std::to_string(i) + " disagrees with the chunk" + at(a.offset));
      }
    }
  }
  out.has_summary = true;
  return out;
}

std::vector<std::uint8_t> repair_mcap(std::span<const std::uint8_t> file, Compression compression) {
  const McapContents in = read_mcap(file);
  VectorSink sink;
  McapWriterOptions o;
  o.compression = compression;
  o.profile = in.profile;
  o.library = in.library;
  McapWriter w(sink, o);
  for (const auto& [id, s] : in.schemas) w.add_schema(s.name, s.encoding, s.data, id);
  for (const auto& [id, c] : in.channels) w.add_channel(c.schema_id, c.topic, c.message_encoding, c.metadata, id);
  for (const auto& m : in.messages) w.write_message(m.channel_id, m.sequence, m.log_time, m.publish_time, m.data);
  w.finish();
  return std::move(sink.data);
}

}  // namespace antiswing::recording
