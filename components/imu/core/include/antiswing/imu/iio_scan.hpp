#pragma once
/// Linux IIO buffered-capture records (docs/imu.md, "Device format"): the scan-element type
/// strings of /sys/bus/iio/devices/iio:deviceN/scan_elements/<channel>_type, the layout of one
/// record ("scan") in /dev/iio:deviceN, and the extraction of a channel's value. Pure: bytes
/// in, integers out.
///
/// Type string (kernel Documentation/ABI/testing/sysfs-bus-iio, "_type"):
///   [be|le]:[s|u]<bits>/<storagebits>[X<repeat>]>><shift>     e.g. "le:s16/16>>0", "be:u12/16>>4"
/// A value is read from `storagebits` bits in the given byte order, shifted right by `shift`,
/// masked to `bits` bits and sign-extended when signed.
/// Layout (the kernel's iio_compute_scan_bytes): enabled channels in increasing `_index`;
/// each occupies storagebits/8 * repeat bytes, aligned to that size; the record size is
/// rounded up to the largest element size.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace antiswing::imu {

struct ScanType {
  bool big_endian = false;
  bool is_signed = true;
  int bits = 16;          ///< significant bits
  int storage_bits = 16;  ///< 8, 16, 32 or 64
  int shift = 0;          ///< right shift before masking
  int repeat = 1;         ///< elements of this channel in a record
  bool operator==(const ScanType&) const = default;
  /// Bytes of one element.
  [[nodiscard]] std::size_t storage_bytes() const { return static_cast<std::size_t>(storage_bits / 8); }
};

/// Parses a type string; nullopt when it is malformed or inconsistent (storage not 8/16/32/64,
/// bits 0 or > storage, shift + bits > storage, repeat 0).
std::optional<ScanType> parse_scan_type(std::string_view s);
/// The kernel's text for `t` (inverse of parse_scan_type).
std::string format_scan_type(const ScanType& t);

/// One enabled scan element.
struct ScanChannel {
  std::string name;  ///< e.g. "in_anglvel_x", "in_timestamp"
  int index = 0;     ///< scan_elements/<name>_index
  ScanType type;
};

/// Where each enabled channel sits in a record.
struct ScanLayout {
  struct Slot {
    std::string name;
    std::size_t offset = 0;  ///< bytes from the record start
    ScanType type;
  };
  std::vector<Slot> slots;      ///< in index order
  std::size_t record_size = 0;  ///< bytes
  /// The slot of channel `name`, or nullptr.
  [[nodiscard]] const Slot* find(std::string_view name) const;
};

/// Layout of the records of `channels` (any order; duplicates of an index: nullopt).
std::optional<ScanLayout> compute_layout(std::vector<ScanChannel> channels);

/// Value of element `element` of a channel of type `t` whose first byte is `p`
/// (p must hold storage_bytes() * (element + 1) bytes).
std::int64_t extract(const std::uint8_t* p, const ScanType& t, int element = 0);
/// Writes `value` as a channel of type `t` at `p` (shifted, in byte order; for tests and
/// writers of recorded streams).
void insert(std::uint8_t* p, const ScanType& t, std::int64_t value, int element = 0);

}  // namespace antiswing::imu
