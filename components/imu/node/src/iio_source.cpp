#include "antiswing/imu_node/iio_source.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace antiswing::imu_node {
namespace {

namespace fs = std::filesystem;

const std::array<const char*, 3> kAxes{"x", "y", "z"};

std::optional<std::string> read_text(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return std::nullopt;
  std::stringstream ss;
  ss << f.rdbuf();
  std::string s = ss.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::optional<double> read_number(const fs::path& p) {
  const auto s = read_text(p);
  if (!s || s->empty()) return std::nullopt;
  try {
    std::size_t pos = 0;
    const double v = std::stod(*s, &pos);
    if (pos != s->size()) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

bool write_text(const fs::path& p, const std::string& v) {
  std::ofstream f(p);
  if (!f) return false;
  f << v << "\n";
  return static_cast<bool>(f);
}

/// `_scale` / `_offset` of channel <type>_<axis>, or the shared <type>_ form.
std::optional<double> channel_attr(const fs::path& dir, const std::string& type, const char* axis, const char* attr) {
  if (auto v = read_number(dir / ("in_" + type + "_" + axis + "_" + attr))) return v;
  return read_number(dir / ("in_" + type + "_" + attr));
}

}  // namespace

SysfsIioSource::SysfsIioSource(SysfsIioConfig c) : c_(std::move(c)) {}

SysfsIioSource::~SysfsIioSource() { close(); }

std::string SysfsIioSource::describe() const {
  if (!dir_.empty()) return dir_;
  return c_.sysfs_root + "/" + (c_.device.empty() ? "<name " + c_.device_name + ">" : c_.device);
}

IioResult SysfsIioSource::open() {
  close();
  info_ = {};
  std::error_code ec;
  fs::path dir;
  std::string devname = c_.device;
  if (!devname.empty()) {
    dir = fs::path(c_.sysfs_root) / devname;
    if (!fs::is_directory(dir, ec)) return {IioStatus::kMissing, dir.string() + ": no such IIO device"};
  } else {
    for (const auto& e : fs::directory_iterator(c_.sysfs_root, ec)) {
      const auto n = e.path().filename().string();
      if (n.rfind("iio:device", 0) != 0) continue;
      if (read_text(e.path() / "name") == c_.device_name) {
        dir = e.path();
        devname = n;
        break;
      }
    }
    if (dir.empty()) return {IioStatus::kMissing, c_.sysfs_root + ": no IIO device named '" + c_.device_name + "'"};
  }
  dir_ = dir.string();
  info_.path = dir_;
  info_.name = read_text(dir / "name").value_or("");
  for (std::size_t i = 0; i < 3; ++i) {
    for (const std::string type : {"anglvel", "accel"}) {
      auto& cs = type == "anglvel" ? info_.scales.anglvel[i] : info_.scales.accel[i];
      const auto scale = channel_attr(dir, type, kAxes[i], "scale");
      if (!scale)
        return {IioStatus::kError, fmt::format("{}: no in_{}_{}_scale (nor in_{}_scale)", dir_, type, kAxes[i], type)};
      cs.scale = *scale;
      cs.offset = channel_attr(dir, type, kAxes[i], "offset").value_or(0.0);
    }
  }
  if (c_.configure && c_.sampling_frequency_hz > 0.0 && fs::exists(dir / "sampling_frequency", ec))
    write_text(dir / "sampling_frequency", std::to_string(c_.sampling_frequency_hz));
  info_.sampling_frequency_hz = read_number(dir / "sampling_frequency").value_or(0.0);

  info_.buffered = c_.buffered;
  if (c_.buffered) {
    const fs::path se = dir / "scan_elements";
    if (!fs::is_directory(se, ec)) return {IioStatus::kError, dir_ + ": no scan_elements directory (buffered mode)"};
    static const std::array<const char*, 7> kWanted{"in_anglvel_x", "in_anglvel_y", "in_anglvel_z", "in_accel_x",
                                                    "in_accel_y",   "in_accel_z",   "in_timestamp"};
    if (c_.configure) {
      write_text(dir / "buffer" / "enable", "0");  // the scan can only change while disabled
      for (const char* w : kWanted) {
        if (fs::exists(se / (std::string(w) + "_en"), ec)) write_text(se / (std::string(w) + "_en"), "1");
      }
      if (fs::exists(dir / "current_timestamp_clock", ec)) write_text(dir / "current_timestamp_clock", "monotonic");
      write_text(dir / "buffer" / "length", std::to_string(c_.buffer_length));
    }
    // Every enabled element shapes the record, wanted or not.
    std::vector<imu::ScanChannel> channels;
    for (const auto& e : fs::directory_iterator(se, ec)) {
      const auto n = e.path().filename().string();
      if (n.size() < 4 || n.substr(n.size() - 3) != "_en") continue;
      if (read_number(e.path()).value_or(0.0) != 1.0) continue;
      const std::string ch = n.substr(0, n.size() - 3);
      const auto idx = read_number(se / (ch + "_index"));
      const auto type_text = read_text(se / (ch + "_type"));
      const auto type = type_text ? imu::parse_scan_type(*type_text) : std::nullopt;
      if (!idx || !type)
        return {IioStatus::kError,
                dir_ + ": scan element " + ch + ": bad _index or _type '" + type_text.value_or("") + "'"};
      channels.push_back({ch, static_cast<int>(*idx), *type});
    }
    auto layout = imu::compute_layout(channels);
    if (!layout || layout->record_size == 0) return {IioStatus::kError, dir_ + ": no usable scan elements enabled"};
    info_.layout = *layout;
    for (std::size_t i = 0; i < kWanted.size(); ++i) {
      slots_[i] = info_.layout.find(kWanted[i]);
      if (slots_[i] == nullptr && i < 6)
        return {IioStatus::kError, dir_ + ": scan element " + kWanted[i] + " not enabled"};
    }
    if (c_.configure) write_text(dir / "buffer" / "enable", "1");
    const std::string dev = (fs::path(c_.dev_root) / devname).string();
    fd_ = ::open(dev.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
      const int err = errno;
      return {err == ENOENT ? IioStatus::kMissing : IioStatus::kError, dev + ": " + std::strerror(err)};
    }
  }
  open_ = true;
  return {};
}

void SysfsIioSource::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!tail_.empty()) ++truncated_;
  tail_.clear();
  open_ = false;
}

IioResult SysfsIioSource::read(std::vector<IioRawSample>& out) {
  if (!open_) return {IioStatus::kError, describe() + ": not open"};
  return c_.buffered ? read_buffer(out) : read_sysfs(out);
}

IioResult SysfsIioSource::read_sysfs(std::vector<IioRawSample>& out) {
  IioRawSample s;
  const fs::path dir(dir_);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto g = read_number(dir / (std::string("in_anglvel_") + kAxes[i] + "_raw"));
    const auto a = read_number(dir / (std::string("in_accel_") + kAxes[i] + "_raw"));
    if (!g || !a) {
      std::error_code ec;
      if (!fs::is_directory(dir, ec)) return {IioStatus::kDisconnected, dir_ + ": the device went away"};
      return {IioStatus::kError, dir_ + ": unreadable or non-numeric in_*_" + kAxes[i] + "_raw"};
    }
    s.anglvel[i] = static_cast<std::int64_t>(*g);
    s.accel[i] = static_cast<std::int64_t>(*a);
  }
  out.push_back(s);
  return {};
}

IioResult SysfsIioSource::read_buffer(std::vector<IioRawSample>& out) {
  const std::size_t rec = info_.layout.record_size;
  std::array<std::uint8_t, 4096> buf{};
  bool got = false;
  for (;;) {
    const ssize_t n = ::read(fd_, buf.data(), buf.size());
    if (n > 0) {
      tail_.insert(tail_.end(), buf.begin(), buf.begin() + n);
      got = true;
      continue;
    }
    if (n == 0) break;  // a file or FIFO with nothing more now
    const int err = errno;
    if (err == EINTR) continue;
    if (err == EAGAIN || err == EWOULDBLOCK) break;
    return {err == ENODEV ? IioStatus::kDisconnected : IioStatus::kError, dir_ + ": read: " + std::strerror(err)};
  }
  std::error_code ec;
  if (!got && !fs::is_directory(dir_, ec)) return {IioStatus::kDisconnected, dir_ + ": the device went away"};
  std::size_t pos = 0;
  for (; tail_.size() - pos >= rec; pos += rec) {
    const std::uint8_t* p = tail_.data() + pos;
    IioRawSample s;
    for (std::size_t i = 0; i < 3; ++i) {
      s.anglvel[i] = imu::extract(p + slots_[i]->offset, slots_[i]->type);
      s.accel[i] = imu::extract(p + slots_[i + 3]->offset, slots_[i + 3]->type);
    }
    if (slots_[6] != nullptr) s.timestamp_ns = imu::extract(p + slots_[6]->offset, slots_[6]->type);
    out.push_back(s);
  }
  tail_.erase(tail_.begin(), tail_.begin() + static_cast<std::ptrdiff_t>(pos));
  return {};
}

void MemoryIioSource::set_present(bool p) {
  if (!p && open_) lost_ = true;
  if (!p) queue_.clear();
  present_ = p;
}

IioResult MemoryIioSource::open() {
  if (!present_) return {IioStatus::kMissing, "memory-imu: no such IIO device"};
  open_ = true;
  lost_ = false;
  ++opens_;
  return {};
}

IioResult MemoryIioSource::read(std::vector<IioRawSample>& out) {
  if (!open_) return {IioStatus::kError, "memory-imu: not open"};
  if (lost_) return {IioStatus::kDisconnected, "memory-imu: the device went away"};
  while (!queue_.empty()) {
    out.push_back(queue_.front());
    queue_.pop_front();
  }
  return {};
}

}  // namespace antiswing::imu_node
