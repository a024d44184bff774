#include "antiswing/natnet/natnet.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <type_traits>

namespace antiswing::natnet {

static_assert(std::endian::native == std::endian::little, "the codec copies little-endian fields directly");

std::string Version::str() const { return std::to_string(major) + "." + std::to_string(minor); }

bool decodable(Version v) { return v == kV30 || v == kV31 || v.major == 4; }

std::optional<Version> parse_version(std::string_view s) {
  const auto dot = s.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 >= s.size()) return std::nullopt;
  unsigned a = 0, b = 0;
  const auto* p = s.data();
  const auto r1 = std::from_chars(p, p + dot, a);
  const auto r2 = std::from_chars(p + dot + 1, p + s.size(), b);
  if (r1.ec != std::errc{} || r1.ptr != p + dot || r2.ec != std::errc{} || r2.ptr != p + s.size()) return std::nullopt;
  if (a > 255 || b > 255) return std::nullopt;
  return Version{static_cast<std::uint8_t>(a), static_cast<std::uint8_t>(b)};
}

const char* error_name(Error e) {
  switch (e) {
    case Error::kNone: return "none";
    case Error::kTruncatedHeader: return "truncated_header";
    case Error::kOversized: return "oversized";
    case Error::kWrongMessage: return "wrong_message";
    case Error::kLengthMismatch: return "length_mismatch";
    case Error::kTrailingBytes: return "trailing_bytes";
    case Error::kTruncated: return "truncated";
    case Error::kNegativeCount: return "negative_count";
    case Error::kCountTooLarge: return "count_too_large";
    case Error::kUnterminatedString: return "unterminated_string";
    case Error::kSectionSize: return "section_size";
    case Error::kUnknownDataset: return "unknown_dataset";
    case Error::kBadEndTag: return "bad_end_tag";
    case Error::kUnparsedBytes: return "unparsed_bytes";
    case Error::kUnsupportedVersion: return "unsupported_version";
  }
  return "unknown";
}

namespace {

bool is_supported(Version v) {
  return std::find(kSupportedVersions.begin(), kSupportedVersions.end(), v) != kSupportedVersions.end();
}
bool sized_sections(Version v) { return v >= kV41; }

// ---- writing ----------------------------------------------------------------

class Writer {
 public:
  explicit Writer(std::uint16_t id) {
    out_.reserve(512);
    put(id);
    put(std::uint16_t{0});  // length, patched by finish()
  }
  template <class T>
  void put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }
  void put_count(std::size_t n) { put(static_cast<std::int32_t>(n)); }
  void put_vec3(const Vec3f& v) {
    for (float f : v) put(f);
  }
  void put_quat(const std::array<float, 4>& q) {
    for (float f : q) put(f);
  }
  void put_cstring(const std::string& s) {
    // Names are C strings on the wire: cut at an embedded NUL.
    const std::size_t n = std::min(s.find('\0'), s.size());
    out_.insert(out_.end(), s.begin(), s.begin() + static_cast<std::ptrdiff_t>(n));
    out_.push_back(0);
  }
  /// A fixed field of `n` bytes: the string cut to n - 1, NUL-padded.
  void put_fixed_string(const std::string& s, std::size_t n) {
    const std::size_t len = std::min({s.find('\0'), s.size(), n - 1});
    out_.insert(out_.end(), s.begin(), s.begin() + static_cast<std::ptrdiff_t>(len));
    out_.insert(out_.end(), n - len, 0);
  }
  template <std::size_t N>
  void put_bytes(const std::array<std::uint8_t, N>& a) {
    out_.insert(out_.end(), a.begin(), a.end());
  }
  /// Placeholder i32 for a byte count; returns its position.
  std::size_t reserve_i32() {
    const std::size_t at = out_.size();
    put(std::int32_t{0});
    return at;
  }
  /// Writes the number of bytes after the placeholder at `at`.
  void patch_size(std::size_t at) {
    const auto n = static_cast<std::int32_t>(out_.size() - at - 4);
    std::memcpy(out_.data() + at, &n, sizeof(n));
  }
  std::vector<std::uint8_t> finish() {
    const std::size_t payload = out_.size() - kHeaderBytes;
    if (payload > 65535) return {};
    const auto len = static_cast<std::uint16_t>(payload);
    std::memcpy(out_.data() + 2, &len, sizeof(len));
    return std::move(out_);
  }

 private:
  std::vector<std::uint8_t> out_;
};

void put_rigid_body(Writer& w, const RigidBody& rb) {
  w.put(rb.id);
  w.put_vec3(rb.position);
  w.put_quat(rb.orientation);
  w.put(rb.mean_error);
  w.put(rb.params);
}

void put_device(Writer& w, const AnalogDevice& d) {
  w.put(d.id);
  w.put_count(d.channels.size());
  for (const auto& ch : d.channels) {
    w.put_count(ch.size());
    for (float f : ch) w.put(f);
  }
}

/// Writes a section: count, (4.1: byte count), elements.
template <class C, class F>
void put_section(Writer& w, bool sized, const C& items, F&& put_one) {
  w.put_count(items.size());
  const std::size_t at = sized ? w.reserve_i32() : 0;
  for (const auto& x : items) put_one(x);
  if (sized) w.patch_size(at);
}

// ---- reading ----------------------------------------------------------------

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> b) : b_(b), end_(b.size()) {}

  template <class T>
  bool get(T& v, const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (failed()) return false;
    if (end_ - pos_ < sizeof(T)) return fail(Error::kTruncated, std::string("truncated reading ") + what);
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool get_vec3(Vec3f& v, const char* what) { return get(v[0], what) && get(v[1], what) && get(v[2], what); }
  bool get_quat(std::array<float, 4>& q, const char* what) {
    return get(q[0], what) && get(q[1], what) && get(q[2], what) && get(q[3], what);
  }
  bool skip(std::size_t n, const char* what) {
    if (failed()) return false;
    if (end_ - pos_ < n) return fail(Error::kTruncated, std::string("truncated skipping ") + what);
    pos_ += n;
    return true;
  }
  /// A non-negative i32 count whose elements (at least `min_bytes` each) fit in what is left.
  bool get_count(std::size_t& n, std::size_t min_bytes, const char* what) {
    std::int32_t c = 0;
    if (!get(c, what)) return false;
    if (c < 0) return fail(Error::kNegativeCount, std::string("negative ") + what + " " + std::to_string(c));
    if (min_bytes > 0 && static_cast<std::size_t>(c) > left() / min_bytes)
      return fail(Error::kCountTooLarge, std::string(what) + " " + std::to_string(c) + " exceeds the remaining " +
                                             std::to_string(left()) + " bytes");
    n = static_cast<std::size_t>(c);
    return true;
  }
  bool get_cstring(std::string& s, const char* what) {
    if (failed()) return false;
    const auto* begin = b_.data() + pos_;
    const auto* nul = static_cast<const std::uint8_t*>(std::memchr(begin, 0, left()));
    if (nul == nullptr) return fail(Error::kUnterminatedString, std::string("unterminated ") + what);
    s.assign(reinterpret_cast<const char*>(begin), static_cast<std::size_t>(nul - begin));
    pos_ += static_cast<std::size_t>(nul - begin) + 1;
    return true;
  }
  /// A fixed field of n bytes holding a NUL-terminated (or n-byte) string.
  bool get_fixed_string(std::string& s, std::size_t n, const char* what) {
    if (failed()) return false;
    if (left() < n) return fail(Error::kTruncated, std::string("truncated reading ") + what);
    const auto* begin = reinterpret_cast<const char*>(b_.data() + pos_);
    s.assign(begin, strnlen(begin, n));
    pos_ += n;
    return true;
  }
  template <std::size_t N>
  bool get_bytes(std::array<std::uint8_t, N>& a, const char* what) {
    if (failed()) return false;
    if (left() < N) return fail(Error::kTruncated, std::string("truncated reading ") + what);
    std::memcpy(a.data(), b_.data() + pos_, N);
    pos_ += N;
    return true;
  }
  /// Limits reading to the next `bytes` bytes; returns the previous limit in `saved`.
  bool open(std::int32_t bytes, const char* what, std::size_t& saved) {
    if (failed()) return false;
    if (bytes < 0 || static_cast<std::size_t>(bytes) > left())
      return fail(Error::kSectionSize, std::string(what) + " byte count " + std::to_string(bytes) +
                                           " exceeds the remaining " + std::to_string(left()) + " bytes");
    saved = end_;
    end_ = pos_ + static_cast<std::size_t>(bytes);
    return true;
  }
  void close(std::size_t saved) { end_ = saved; }
  void seek(std::size_t p) { pos_ = p; }
  bool fail(Error code, const std::string& why) {
    if (code_ == Error::kNone) {
      code_ = code;
      error_ = why + " at byte " + std::to_string(pos_ + kHeaderBytes);
    }
    return false;
  }
  /// Replaces a truncation inside a section by a section-size error (its byte count lied).
  void truncated_is_section_size(const char* what) {
    if (code_ == Error::kTruncated) {
      code_ = Error::kSectionSize;
      error_ = std::string(what) + ": content runs past the byte count (" + error_ + ")";
    }
  }
  void clear_error() {
    code_ = Error::kNone;
    error_.clear();
  }
  bool failed() const { return code_ != Error::kNone; }
  std::size_t pos() const { return pos_; }
  std::size_t left() const { return end_ - pos_; }
  std::size_t size() const { return b_.size(); }
  Error code() const { return code_; }
  const std::string& error() const { return error_; }

 private:
  std::span<const std::uint8_t> b_;
  std::size_t pos_ = 0;
  std::size_t end_;
  Error code_ = Error::kNone;
  std::string error_;
};

/// Checks the header of a datagram that must be message `expected`; on success `payload`
/// is the payload. `exact`: the datagram must end where the header says.
bool open_message(std::span<const std::uint8_t> d, std::uint16_t expected, const char* name,
                  std::span<const std::uint8_t>& payload, Error& code, std::string& error) {
  if (d.size() < kHeaderBytes) {
    code = Error::kTruncatedHeader;
    error = "truncated header: " + std::to_string(d.size()) + " bytes";
    return false;
  }
  if (d.size() > kMaxPacketBytes) {
    code = Error::kOversized;
    error = "datagram of " + std::to_string(d.size()) + " bytes exceeds the NatNet maximum " +
            std::to_string(kMaxPacketBytes);
    return false;
  }
  std::uint16_t id = 0, len = 0;
  std::memcpy(&id, d.data(), 2);
  std::memcpy(&len, d.data() + 2, 2);
  if (id != expected) {
    code = Error::kWrongMessage;
    error = "message id " + std::to_string(id) + " is not " + name + " (" + std::to_string(expected) + ")";
    return false;
  }
  if (d.size() - kHeaderBytes < len) {
    code = Error::kLengthMismatch;
    error = "truncated: header announces " + std::to_string(len) + " payload bytes, datagram has " +
            std::to_string(d.size() - kHeaderBytes);
    return false;
  }
  if (d.size() - kHeaderBytes > len) {
    code = Error::kTrailingBytes;
    error = "datagram has " + std::to_string(d.size() - kHeaderBytes - len) + " bytes beyond the announced length";
    return false;
  }
  payload = d.subspan(kHeaderBytes, len);
  return true;
}

constexpr std::size_t kRigidBodyBytes = 4 + 12 + 16 + 4 + 2;
constexpr std::size_t kLabeledMarkerBytes = 4 + 12 + 4 + 2 + 4;

bool get_rigid_body(Reader& r, RigidBody& rb) {
  return r.get(rb.id, "rigid body id") && r.get_vec3(rb.position, "rigid body position") &&
         r.get_quat(rb.orientation, "rigid body orientation") && r.get(rb.mean_error, "rigid body mean error") &&
         r.get(rb.params, "rigid body params");
}

bool get_device(Reader& r, AnalogDevice& d) {
  std::size_t nch = 0;
  if (!r.get(d.id, "device id") || !r.get_count(nch, 4, "channel count")) return false;
  d.channels.resize(nch);
  for (auto& ch : d.channels) {
    std::size_t nf = 0;
    if (!r.get_count(nf, 4, "analog frame count")) return false;
    ch.resize(nf);
    for (auto& f : ch)
      if (!r.get(f, "analog sample")) return false;
  }
  return true;
}

/// How sections of one frame are read.
struct FrameCtx {
  bool sized;    // 4.1+: a byte count follows each count
  bool forward;  // newer than 4.1: a section that does not match is skipped by its byte count
  std::uint32_t* skipped;
};

/// One section: count, (byte count), elements parsed by `get_one(Reader&, T&)`.
template <class T, class F>
bool get_section(Reader& r, const FrameCtx& c, std::vector<T>& items, std::size_t min_bytes, const char* what,
                 F&& get_one) {
  std::size_t n = 0;
  if (!r.get_count(n, min_bytes, what)) return false;
  const auto parse = [&] {
    items.resize(n);
    for (auto& x : items)
      if (!get_one(r, x)) return false;
    return true;
  };
  if (!c.sized) return parse();
  std::int32_t bytes = 0;
  std::size_t saved = 0;
  if (!r.get(bytes, "section byte count") || !r.open(bytes, what, saved)) return false;
  const std::size_t start = r.pos();
  const bool ok = parse() && r.left() == 0;
  if (!ok && c.forward) {  // a newer layout of this section: skip it by its byte count
    r.clear_error();
    items.clear();
    r.seek(start + static_cast<std::size_t>(bytes));
    ++*c.skipped;
  } else if (!ok) {
    r.truncated_is_section_size(what);
    if (!r.failed())
      r.fail(Error::kSectionSize, std::string(what) + ": byte count " + std::to_string(bytes) + " but " +
                                      std::to_string(r.pos() - start) + " bytes of content");
    r.close(saved);
    return false;
  }
  r.close(saved);
  return true;
}

}  // namespace

// ---- frame of data ------------------------------------------------------------------

std::vector<std::uint8_t> encode_frame(const FrameOfData& f, Version v) {
  if (!is_supported(v)) return {};
  const bool sized = sized_sections(v);
  Writer w(kNatFrameOfData);
  w.put(f.frame_number);
  put_section(w, sized, f.marker_sets, [&](const MarkerSet& ms) {
    w.put_cstring(ms.name);
    w.put_count(ms.markers.size());
    for (const auto& m : ms.markers) w.put_vec3(m);
  });
  put_section(w, sized, f.other_markers, [&](const Vec3f& m) { w.put_vec3(m); });
  put_section(w, sized, f.rigid_bodies, [&](const RigidBody& rb) { put_rigid_body(w, rb); });
  put_section(w, sized, f.skeletons, [&](const Skeleton& sk) {
    w.put(sk.id);
    w.put_count(sk.bones.size());
    for (const auto& rb : sk.bones) put_rigid_body(w, rb);
  });
  if (sized) put_section(w, sized, std::vector<int>{}, [](int) {});  // assets: none
  put_section(w, sized, f.labeled_markers, [&](const LabeledMarker& lm) {
    w.put(lm.id);
    w.put_vec3(lm.position);
    w.put(lm.size);
    w.put(lm.params);
    w.put(lm.residual);
  });
  put_section(w, sized, f.force_plates, [&](const AnalogDevice& d) { put_device(w, d); });
  put_section(w, sized, f.devices, [&](const AnalogDevice& d) { put_device(w, d); });
  w.put(f.timecode);
  w.put(f.timecode_sub);
  w.put(f.timestamp);
  w.put(f.camera_mid_exposure_ticks);
  w.put(f.camera_data_received_ticks);
  w.put(f.transmit_ticks);
  if (v >= kV41) {
    w.put(f.precision_timestamp_s);
    w.put(f.precision_timestamp_frac);
  }
  w.put(f.params);
  w.put(std::int32_t{0});  // end-of-data tag
  return w.finish();
}

DecodeResult decode_frame(std::span<const std::uint8_t> datagram, Version v) {
  DecodeResult res;
  if (!decodable(v)) {
    res.code = Error::kUnsupportedVersion;
    res.error = "NatNet " + v.str() + " is not decoded (3.0, 3.1, 4.0, 4.1 and newer 4.x)";
    return res;
  }
  std::span<const std::uint8_t> payload;
  if (!open_message(datagram, kNatFrameOfData, "NAT_FRAMEOFDATA", payload, res.code, res.error)) return res;
  Reader r(payload);
  FrameOfData f;
  const FrameCtx c{sized_sections(v), v > kV41, &f.sections_skipped};
  r.get(f.frame_number, "frame number");
  get_section(r, c, f.marker_sets, 5, "marker set count", [](Reader& rr, MarkerSet& ms) {
    std::size_t nm = 0;
    if (!rr.get_cstring(ms.name, "marker set name") || !rr.get_count(nm, 12, "marker count")) return false;
    ms.markers.resize(nm);
    for (auto& m : ms.markers)
      if (!rr.get_vec3(m, "marker position")) return false;
    return true;
  });
  get_section(r, c, f.other_markers, 12, "other marker count",
              [](Reader& rr, Vec3f& m) { return rr.get_vec3(m, "other marker position"); });
  get_section(r, c, f.rigid_bodies, kRigidBodyBytes, "rigid body count", get_rigid_body);
  get_section(r, c, f.skeletons, 8, "skeleton count", [](Reader& rr, Skeleton& sk) {
    std::size_t nb = 0;
    if (!rr.get(sk.id, "skeleton id") || !rr.get_count(nb, kRigidBodyBytes, "bone count")) return false;
    sk.bones.resize(nb);
    for (auto& rb : sk.bones)
      if (!get_rigid_body(rr, rb)) return false;
    return true;
  });
  if (c.sized && !r.failed()) {  // assets: skipped by their byte count
    std::size_t n = 0;
    std::int32_t bytes = 0;
    std::size_t saved = 0;
    if (r.get_count(n, 0, "asset count") && r.get(bytes, "asset section byte count") &&
        r.open(bytes, "asset section", saved)) {
      r.skip(static_cast<std::size_t>(bytes), "asset section");
      r.close(saved);
      f.assets_skipped = static_cast<std::uint32_t>(n);
    }
  }
  get_section(r, c, f.labeled_markers, kLabeledMarkerBytes, "labeled marker count", [](Reader& rr, LabeledMarker& lm) {
    return rr.get(lm.id, "labeled marker id") && rr.get_vec3(lm.position, "labeled marker position") &&
           rr.get(lm.size, "labeled marker size") && rr.get(lm.params, "labeled marker params") &&
           rr.get(lm.residual, "labeled marker residual");
  });
  get_section(r, c, f.force_plates, 8, "force plate count", get_device);
  get_section(r, c, f.devices, 8, "device count", get_device);
  r.get(f.timecode, "timecode");
  r.get(f.timecode_sub, "timecode sub-frame");
  r.get(f.timestamp, "timestamp");
  r.get(f.camera_mid_exposure_ticks, "camera mid-exposure timestamp");
  r.get(f.camera_data_received_ticks, "camera data-received timestamp");
  r.get(f.transmit_ticks, "transmit timestamp");
  if (v >= kV41) {
    r.get(f.precision_timestamp_s, "precision timestamp");
    r.get(f.precision_timestamp_frac, "precision timestamp fraction");
  }
  if (c.forward && !r.failed()) {
    // Newer suffix fields may follow; params and the end tag are the last 6 bytes.
    if (r.left() < 6) {
      r.fail(Error::kTruncated, "truncated reading frame params");
    } else {
      r.seek(r.pos() + r.left() - 6);
    }
  }
  r.get(f.params, "frame params");
  std::int32_t eod = -1;
  if (r.get(eod, "end-of-data tag") && eod != 0)
    r.fail(Error::kBadEndTag, "end-of-data tag " + std::to_string(eod) + " is not 0");
  if (!r.failed() && r.left() != 0)
    r.fail(Error::kUnparsedBytes, std::to_string(r.left()) + " unparsed bytes before the end");
  if (r.failed()) {
    res.code = r.code();
    res.error = r.error();
    return res;
  }
  res.frame = std::move(f);
  return res;
}

// ---- command channel ----------------------------------------------------------------

std::optional<std::uint16_t> message_id(std::span<const std::uint8_t> d) {
  if (d.size() < kHeaderBytes) return std::nullopt;
  std::uint16_t id = 0;
  std::memcpy(&id, d.data(), 2);
  return id;
}

std::vector<std::uint8_t> encode_empty(std::uint16_t id) { return Writer(id).finish(); }

std::vector<std::uint8_t> encode_text(std::uint16_t id, const std::string& text) {
  Writer w(id);
  w.put_cstring(text.substr(0, 60000));
  return w.finish();
}

std::vector<std::uint8_t> encode_connect(const ConnectRequest& c) {
  Writer w(kNatConnect);
  w.put_fixed_string(c.client_name, kNameBytes);
  w.put_bytes(c.client_version);
  w.put_bytes(c.natnet_version);
  return w.finish();
}

Decoded<ConnectRequest> decode_connect(std::span<const std::uint8_t> datagram) {
  Decoded<ConnectRequest> res;
  std::span<const std::uint8_t> payload;
  if (!open_message(datagram, kNatConnect, "NAT_CONNECT", payload, res.code, res.error)) return res;
  ConnectRequest c;
  if (payload.empty()) {
    c.client_name.clear();
    c.client_version = {0, 0, 0, 0};
    res.value = c;
    return res;
  }
  Reader r(payload);
  r.get_fixed_string(c.client_name, kNameBytes, "client name");
  r.get_bytes(c.client_version, "client version");
  r.get_bytes(c.natnet_version, "requested NatNet version");
  if (r.failed()) {
    res.code = r.code();
    res.error = r.error();
    return res;
  }
  res.value = c;  // longer payloads (other clients' padding) are accepted
  return res;
}

std::vector<std::uint8_t> encode_server_info(const ServerInfo& s) {
  Writer w(kNatServerInfo);
  w.put_fixed_string(s.application, kNameBytes);
  w.put_bytes(s.app_version);
  w.put_bytes(s.natnet_version);
  if (s.has_connection_info) {
    w.put(s.clock_frequency_hz);
    w.put(s.data_port);
    w.put(static_cast<std::uint8_t>(s.multicast ? 1 : 0));
    w.put_bytes(s.multicast_group);
  }
  return w.finish();
}

Decoded<ServerInfo> decode_server_info(std::span<const std::uint8_t> datagram) {
  Decoded<ServerInfo> res;
  std::span<const std::uint8_t> payload;
  if (!open_message(datagram, kNatServerInfo, "NAT_SERVERINFO", payload, res.code, res.error)) return res;
  Reader r(payload);
  ServerInfo s;
  r.get_fixed_string(s.application, kNameBytes, "application name");
  r.get_bytes(s.app_version, "application version");
  r.get_bytes(s.natnet_version, "NatNet version");
  s.has_connection_info = !r.failed() && r.left() > 0;
  if (s.has_connection_info) {
    std::uint8_t mc = 0;
    r.get(s.clock_frequency_hz, "clock frequency");
    r.get(s.data_port, "data port");
    r.get(mc, "multicast flag");
    r.get_bytes(s.multicast_group, "multicast group");
    s.multicast = mc != 0;
  }
  if (r.failed()) {
    res.code = r.code();
    res.error = r.error();
    return res;
  }
  res.value = s;  // newer servers may append fields: ignored
  return res;
}

// ---- model definitions ----------------------------------------------------------------

const RigidBodyDescription* ModelDefinitions::find(std::string_view name) const {
  for (const auto& rb : rigid_bodies)
    if (rb.name == name) return &rb;
  return nullptr;
}

const RigidBodyDescription* ModelDefinitions::find(std::int32_t id) const {
  for (const auto& rb : rigid_bodies)
    if (rb.id == id) return &rb;
  return nullptr;
}

namespace {

void put_rigid_body_description(Writer& w, const RigidBodyDescription& rb, Version v) {
  w.put_cstring(rb.name);
  w.put(rb.id);
  w.put(rb.parent_id);
  w.put_vec3(rb.offset);
  w.put_count(rb.markers.size());
  for (const auto& m : rb.markers) w.put_vec3(m.offset);
  for (const auto& m : rb.markers) w.put(m.active_label);
  if (v >= kV40)
    for (const auto& m : rb.markers) w.put_cstring(m.name);
}

bool get_rigid_body_description(Reader& r, RigidBodyDescription& rb, Version v) {
  std::size_t n = 0;
  if (!(r.get_cstring(rb.name, "rigid body name") && r.get(rb.id, "rigid body id") &&
        r.get(rb.parent_id, "rigid body parent id") && r.get_vec3(rb.offset, "rigid body offset") &&
        r.get_count(n, v >= kV40 ? 17 : 16, "rigid body marker count")))
    return false;
  rb.markers.resize(n);
  for (auto& m : rb.markers)
    if (!r.get_vec3(m.offset, "marker offset")) return false;
  for (auto& m : rb.markers)
    if (!r.get(m.active_label, "marker active label")) return false;
  if (v >= kV40)
    for (auto& m : rb.markers)
      if (!r.get_cstring(m.name, "marker name")) return false;
  return true;
}

bool skip_names(Reader& r, const char* what) {
  std::size_t n = 0;
  if (!r.get_count(n, 1, what)) return false;
  std::string s;
  for (std::size_t i = 0; i < n; ++i)
    if (!r.get_cstring(s, "channel name")) return false;
  return true;
}

bool skip_force_plate_description(Reader& r) {
  std::int32_t id = 0, type = 0, data_type = 0;
  std::string serial;
  return r.get(id, "force plate id") && r.get_cstring(serial, "force plate serial") &&
         r.skip(4 + 4 + 12 + 12 * 12 * 4 + 4 * 3 * 4, "force plate geometry") && r.get(type, "force plate type") &&
         r.get(data_type, "force plate channel data type") && skip_names(r, "force plate channel count");
}

bool skip_device_description(Reader& r) {
  std::int32_t id = 0, type = 0, data_type = 0;
  std::string name, serial;
  return r.get(id, "device id") && r.get_cstring(name, "device name") && r.get_cstring(serial, "device serial") &&
         r.get(type, "device type") && r.get(data_type, "device channel data type") &&
         skip_names(r, "device channel count");
}

}  // namespace

std::vector<std::uint8_t> encode_model_definitions(const ModelDefinitions& m, Version v) {
  if (!is_supported(v)) return {};
  const bool sized = sized_sections(v);
  Writer w(kNatModelDef);
  w.put_count(m.marker_sets.size() + m.rigid_bodies.size() + m.skeletons.size() + m.cameras.size());
  const auto dataset = [&](std::int32_t type, auto&& body) {
    w.put(type);
    const std::size_t at = sized ? w.reserve_i32() : 0;
    body();
    if (sized) w.patch_size(at);
  };
  for (const auto& ms : m.marker_sets)
    dataset(kDatasetMarkerSet, [&] {
      w.put_cstring(ms.name);
      w.put_count(ms.markers.size());
      for (const auto& n : ms.markers) w.put_cstring(n);
    });
  for (const auto& rb : m.rigid_bodies) dataset(kDatasetRigidBody, [&] { put_rigid_body_description(w, rb, v); });
  for (const auto& sk : m.skeletons)
    dataset(kDatasetSkeleton, [&] {
      w.put_cstring(sk.name);
      w.put(sk.id);
      w.put_count(sk.bones.size());
      for (const auto& rb : sk.bones) put_rigid_body_description(w, rb, v);
    });
  for (const auto& cam : m.cameras)
    dataset(kDatasetCamera, [&] {
      w.put_cstring(cam.name);
      w.put_vec3(cam.position);
      w.put_quat(cam.orientation);
    });
  return w.finish();
}

Decoded<ModelDefinitions> decode_model_definitions(std::span<const std::uint8_t> datagram, Version v) {
  Decoded<ModelDefinitions> res;
  if (!decodable(v)) {
    res.code = Error::kUnsupportedVersion;
    res.error = "NatNet " + v.str() + " is not decoded";
    return res;
  }
  std::span<const std::uint8_t> payload;
  if (!open_message(datagram, kNatModelDef, "NAT_MODELDEF", payload, res.code, res.error)) return res;
  Reader r(payload);
  ModelDefinitions m;
  const bool sized = sized_sections(v);
  const bool forward = v > kV41;
  // Layout of nested descriptions: newer-than-4.1 rigid bodies are read as 4.1 up to their offset.
  const Version layout = forward ? kV41 : v;
  std::size_t n = 0;
  r.get_count(n, sized ? 9 : 5, "dataset count");
  for (std::size_t i = 0; i < n && !r.failed(); ++i) {
    std::int32_t type = -1;
    std::int32_t bytes = 0;
    std::size_t saved = 0;
    if (!r.get(type, "dataset type")) break;
    if (sized && !(r.get(bytes, "dataset byte count") && r.open(bytes, "dataset", saved))) break;
    const std::size_t start = r.pos();
    bool ok = true;
    switch (type) {
      case kDatasetMarkerSet: {
        MarkerSetDescription ms;
        std::size_t nm = 0;
        ok = r.get_cstring(ms.name, "marker set name") && r.get_count(nm, 1, "marker name count");
        for (std::size_t k = 0; ok && k < nm; ++k) {
          ms.markers.emplace_back();
          ok = r.get_cstring(ms.markers.back(), "marker name");
        }
        if (ok) m.marker_sets.push_back(std::move(ms));
        break;
      }
      case kDatasetRigidBody: {
        RigidBodyDescription rb;
        if (forward) {  // the common prefix only; the rest is skipped by the byte count
          ok = r.get_cstring(rb.name, "rigid body name") && r.get(rb.id, "rigid body id") &&
               r.get(rb.parent_id, "rigid body parent id") && r.get_vec3(rb.offset, "rigid body offset");
          if (ok) r.seek(start + static_cast<std::size_t>(bytes));
        } else {
          ok = get_rigid_body_description(r, rb, layout);
        }
        if (ok) m.rigid_bodies.push_back(std::move(rb));
        break;
      }
      case kDatasetSkeleton: {
        SkeletonDescription sk;
        std::size_t nb = 0;
        ok = r.get_cstring(sk.name, "skeleton name") && r.get(sk.id, "skeleton id") &&
             r.get_count(nb, 25, "skeleton bone count");
        sk.bones.resize(ok ? nb : 0);
        for (auto& rb : sk.bones)
          if (ok) ok = get_rigid_body_description(r, rb, layout);
        if (ok) m.skeletons.push_back(std::move(sk));
        break;
      }
      case kDatasetCamera: {
        CameraDescription cam;
        ok = r.get_cstring(cam.name, "camera name") && r.get_vec3(cam.position, "camera position") &&
             r.get_quat(cam.orientation, "camera orientation");
        if (ok) m.cameras.push_back(std::move(cam));
        break;
      }
      case kDatasetForcePlate:
        ok = sized ? r.skip(static_cast<std::size_t>(bytes), "force plate") : skip_force_plate_description(r);
        if (ok) ++m.datasets_skipped;
        break;
      case kDatasetDevice:
        ok = sized ? r.skip(static_cast<std::size_t>(bytes), "device") : skip_device_description(r);
        if (ok) ++m.datasets_skipped;
        break;
      default:
        if (sized) {
          ok = r.skip(static_cast<std::size_t>(bytes), "dataset");
          if (ok) ++m.datasets_skipped;
        } else {
          ok = r.fail(Error::kUnknownDataset,
                      "dataset type " + std::to_string(type) + " cannot be skipped before NatNet 4.1 (no byte count)");
        }
    }
    if (!ok) {
      if (sized) r.truncated_is_section_size("dataset");
      break;
    }
    if (sized) {
      if (r.left() != 0 && !forward) {
        r.fail(Error::kSectionSize, "dataset type " + std::to_string(type) + ": byte count " + std::to_string(bytes) +
                                        " but " + std::to_string(r.pos() - start) + " bytes of content");
        break;
      }
      r.seek(start + static_cast<std::size_t>(bytes));
      r.close(saved);
    }
  }
  if (!r.failed() && r.left() != 0)
    r.fail(Error::kUnparsedBytes, std::to_string(r.left()) + " unparsed bytes after the last dataset");
  if (r.failed()) {
    res.code = r.code();
    res.error = r.error();
    return res;
  }
  res.value = std::move(m);
  return res;
}

// ---- coordinate frames --------------------------------------------------------------

Eigen::Vector3d position_to_world(const Vec3f& p, UpAxis up) {
  if (up == UpAxis::kZ) return Eigen::Vector3d(p[0], p[1], p[2]);
  return Eigen::Vector3d(p[2], p[0], p[1]);
}

Eigen::Quaterniond orientation_to_world(const std::array<float, 4>& q, UpAxis up) {
  // Conjugation by the fixed frame rotation C permutes the vector part like a position.
  const Vec3f v{q[0], q[1], q[2]};
  const Eigen::Vector3d vw = position_to_world(v, up);
  return Eigen::Quaterniond(q[3], vw.x(), vw.y(), vw.z());
}

Vec3f position_from_world(const Eigen::Vector3d& p, UpAxis up) {
  if (up == UpAxis::kZ) return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
  // Inverse of (x_W, y_W, z_W) = (z_M, x_M, y_M).
  return {static_cast<float>(p.y()), static_cast<float>(p.z()), static_cast<float>(p.x())};
}

std::array<float, 4> orientation_from_world(const Eigen::Quaterniond& q, UpAxis up) {
  const Vec3f v = position_from_world(q.vec(), up);
  return {v[0], v[1], v[2], static_cast<float>(q.w())};
}

}  // namespace antiswing::natnet
