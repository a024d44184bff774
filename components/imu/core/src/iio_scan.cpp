#include "antiswing/imu/iio_scan.hpp"

#include <algorithm>
#include <charconv>

namespace antiswing::imu {
namespace {

/// Parses a decimal integer at the front of `s`, advancing it.
bool take_int(std::string_view& s, int& out) {
  const auto* b = s.data();
  const auto* e = s.data() + s.size();
  const auto r = std::from_chars(b, e, out);
  if (r.ec != std::errc() || r.ptr == b) return false;
  s.remove_prefix(static_cast<std::size_t>(r.ptr - b));
  return true;
}

bool take(std::string_view& s, std::string_view prefix) {
  if (s.substr(0, prefix.size()) != prefix) return false;
  s.remove_prefix(prefix.size());
  return true;
}

}  // namespace

std::optional<ScanType> parse_scan_type(std::string_view s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.remove_suffix(1);
  ScanType t;
  if (take(s, "le:")) {
    t.big_endian = false;
  } else if (take(s, "be:")) {
    t.big_endian = true;
  } else {
    return std::nullopt;
  }
  if (take(s, "s")) {
    t.is_signed = true;
  } else if (take(s, "u")) {
    t.is_signed = false;
  } else {
    return std::nullopt;
  }
  if (!take_int(s, t.bits) || !take(s, "/") || !take_int(s, t.storage_bits)) return std::nullopt;
  t.repeat = 1;
  if (take(s, "X") && !take_int(s, t.repeat)) return std::nullopt;
  if (!take(s, ">>") || !take_int(s, t.shift) || !s.empty()) return std::nullopt;
  const bool storage_ok = t.storage_bits == 8 || t.storage_bits == 16 || t.storage_bits == 32 || t.storage_bits == 64;
  if (!storage_ok || t.bits < 1 || t.bits > t.storage_bits || t.shift < 0 || t.shift + t.bits > t.storage_bits ||
      t.repeat < 1 || t.repeat > 1024)
    return std::nullopt;
  return t;
}

std::string format_scan_type(const ScanType& t) {
  std::string s = t.big_endian ? "be:" : "le:";
  s += t.is_signed ? 's' : 'u';
  s += std::to_string(t.bits) + "/" + std::to_string(t.storage_bits);
  if (t.repeat > 1) s += "X" + std::to_string(t.repeat);
  s += ">>" + std::to_string(t.shift);
  return s;
}

const ScanLayout::Slot* ScanLayout::find(std::string_view name) const {
  for (const auto& s : slots) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::optional<ScanLayout> compute_layout(std::vector<ScanChannel> channels) {
  std::sort(channels.begin(), channels.end(),
            [](const ScanChannel& a, const ScanChannel& b) { return a.index < b.index; });
  ScanLayout l;
  std::size_t bytes = 0;
  std::size_t largest = 1;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (i > 0 && channels[i].index == channels[i - 1].index) return std::nullopt;
    const ScanType& t = channels[i].type;
    const std::size_t length = t.storage_bytes() * static_cast<std::size_t>(t.repeat);
    bytes = (bytes + length - 1) / length * length;
    l.slots.push_back({channels[i].name, bytes, t});
    bytes += length;
    largest = std::max(largest, length);
  }
  l.record_size = (bytes + largest - 1) / largest * largest;
  return l;
}

std::int64_t extract(const std::uint8_t* p, const ScanType& t, int element) {
  const std::size_t n = t.storage_bytes();
  const std::uint8_t* q = p + n * static_cast<std::size_t>(element);
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t byte = t.big_endian ? i : n - 1 - i;
    v = (v << 8) | q[byte];
  }
  v >>= static_cast<unsigned>(t.shift);
  if (t.bits < 64) {
    const std::uint64_t mask = (std::uint64_t{1} << static_cast<unsigned>(t.bits)) - 1;
    v &= mask;
    if (t.is_signed && (v & (std::uint64_t{1} << static_cast<unsigned>(t.bits - 1))) != 0) v |= ~mask;
  }
  return static_cast<std::int64_t>(v);
}

void insert(std::uint8_t* p, const ScanType& t, std::int64_t value, int element) {
  const std::size_t n = t.storage_bytes();
  std::uint8_t* q = p + n * static_cast<std::size_t>(element);
  std::uint64_t v = static_cast<std::uint64_t>(value);
  if (t.bits < 64) v &= (std::uint64_t{1} << static_cast<unsigned>(t.bits)) - 1;
  v <<= static_cast<unsigned>(t.shift);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t byte = t.big_endian ? n - 1 - i : i;
    q[byte] = static_cast<std::uint8_t>(v & 0xffu);
    v >>= 8;
  }
}

}  // namespace antiswing::imu
