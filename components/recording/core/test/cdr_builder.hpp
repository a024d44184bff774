#pragma once
// Test helper: builds XCDR1 little-endian samples (encapsulation 00 01 00 00) field by field,
// with the alignment rules of the encoder, independently of the decoder under test.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace antiswing::recording::test {

class CdrBuilder {
 public:
  explicit CdrBuilder(std::size_t max_align = 8, std::uint8_t rep = 0x01) : max_align_(max_align) {
    b_ = {0x00, rep, 0x00, 0x00};
  }
  CdrBuilder& u8(std::uint8_t v) { return raw(&v, 1); }
  CdrBuilder& u32(std::uint32_t v) { return raw(&v, 4); }
  CdrBuilder& u64(std::uint64_t v) { return raw(&v, 8); }
  CdrBuilder& f64(double v) { return raw(&v, 8); }
  CdrBuilder& chars(const std::string& s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) b_.push_back(i < s.size() ? static_cast<std::uint8_t>(s[i]) : 0);
    return *this;
  }
  std::vector<std::uint8_t> bytes() const { return b_; }

 private:
  CdrBuilder& raw(const void* p, std::size_t n) {
    const std::size_t a = n < max_align_ ? n : max_align_;
    while ((b_.size() - 4) % a != 0) b_.push_back(0);
    const auto* c = static_cast<const std::uint8_t*>(p);
    b_.insert(b_.end(), c, c + n);
    return *this;
  }
  std::size_t max_align_;
  std::vector<std::uint8_t> b_;
};

/// vehicle_state.idl's VehicleState: q, qd = q / 2, the three flags true, q_std[i] = 0.01 (i + 1),
/// qd_std[i] = 0.02 (i + 1).
inline std::vector<std::uint8_t> vehicle_state_cdr(std::uint64_t ts, const double q[8]) {
  CdrBuilder b;
  b.u64(ts).u64(ts + 1000);
  for (int i = 0; i < 8; ++i) b.f64(q[i]);
  for (int i = 0; i < 8; ++i) b.f64(0.5 * q[i]);
  b.u8(1).u8(1).u8(1);
  for (int i = 0; i < 8; ++i) b.f64(0.01 * (i + 1));  // q_std
  for (int i = 0; i < 8; ++i) b.f64(0.02 * (i + 1));  // qd_std
  return b.bytes();
}

}  // namespace antiswing::recording::test
