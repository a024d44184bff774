#include "antiswing/evdev/event_stream.hpp"

#include <fcntl.h>
#include <linux/input.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>

namespace antiswing::evdev {

// ---- DeviceEventStream --------------------------------------------------------

DeviceEventStream::DeviceEventStream(std::string path) : path_(std::move(path)) {}

DeviceEventStream::~DeviceEventStream() { close(); }

OpenResult DeviceEventStream::open() {
  close();
  const int fd = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    return {err == ENOENT || err == ENODEV || err == ENXIO ? OpenStatus::kMissing : OpenStatus::kError,
            path_ + ": " + std::strerror(err)};
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return {OpenStatus::kError, path_ + ": fstat: " + std::strerror(err)};
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    return {OpenStatus::kError, path_ + ": is a directory, expected an evdev device or a FIFO"};
  }
  fd_ = fd;
  char_device_ = S_ISCHR(st.st_mode);
  monotonic_ = true;
  if (char_device_) {
    int clk = CLOCK_MONOTONIC;
    // Event stamps on the runtime's time base; an old kernel keeps CLOCK_REALTIME.
    if (::ioctl(fd_, EVIOCSCLOCKID, &clk) != 0) monotonic_ = false;
  }
  return {};
}

void DeviceEventStream::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  dropped_bytes_ += assembler_.clear();
}

ReadResult DeviceEventStream::read(std::vector<InputEvent>& out, std::size_t max_events) {
  ReadResult r;
  if (fd_ < 0) return {ReadStatus::kError, 0, path_ + ": not open"};
  std::array<std::uint8_t, 4096> buf{};
  while (r.events < max_events) {
    const ssize_t n = ::read(fd_, buf.data(), buf.size());
    if (n > 0) {
      r.events += assembler_.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), out);
      continue;
    }
    if (n == 0) {
      r.status = ReadStatus::kNoWriter;
      r.message = path_ + ": end of stream (no writer)";
      dropped_bytes_ += assembler_.clear();  // a new writer starts at a record boundary
      return r;
    }
    const int err = errno;
    if (err == EINTR) continue;
    if (err == EAGAIN || err == EWOULDBLOCK) return r;
    r.status = (err == ENODEV) ? ReadStatus::kDisconnected : ReadStatus::kError;
    r.message = path_ + ": read: " + std::strerror(err);
    return r;
  }
  return r;
}

std::optional<AbsInfo> DeviceEventStream::abs_info(std::uint16_t code) {
  if (fd_ < 0 || !char_device_ || code > kAbsMax) return std::nullopt;
  struct input_absinfo a {};
  if (::ioctl(fd_, EVIOCGABS(code), &a) != 0) return std::nullopt;
  return AbsInfo{a.value, a.minimum, a.maximum, a.fuzz, a.flat, a.resolution};
}

// ---- MemoryEventStream --------------------------------------------------------

void MemoryEventStream::push(std::span<const InputEvent> events) {
  const auto b = encode_events(events);
  push_bytes(b);
}

void MemoryEventStream::push(const InputEvent& e) { push(std::span<const InputEvent>(&e, 1)); }

void MemoryEventStream::push_bytes(std::span<const std::uint8_t> bytes) {
  bytes_.insert(bytes_.end(), bytes.begin(), bytes.end());
}

void MemoryEventStream::set_present(bool present) {
  if (!present) {
    if (open_) lost_ = true;
    bytes_.clear();
  }
  present_ = present;
}

OpenResult MemoryEventStream::open() {
  close();
  if (!present_) return {OpenStatus::kMissing, name_ + ": no such device"};
  open_ = true;
  lost_ = false;
  ++opens_;
  return {};
}

void MemoryEventStream::close() {
  open_ = false;
  dropped_bytes_ += assembler_.clear();
}

ReadResult MemoryEventStream::read(std::vector<InputEvent>& out, std::size_t max_events) {
  if (!open_) return {ReadStatus::kError, 0, name_ + ": not open"};
  if (lost_) return {ReadStatus::kDisconnected, 0, name_ + ": device went away"};
  ReadResult r;
  while (!bytes_.empty() && r.events < max_events) {
    const std::size_t n = chunk_ == 0 ? bytes_.size() : std::min(chunk_, bytes_.size());
    std::vector<std::uint8_t> b(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(n));
    bytes_.erase(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(n));
    r.events += assembler_.feed(b, out);
  }
  if (!writer_ && bytes_.empty()) {
    r.status = ReadStatus::kNoWriter;
    r.message = name_ + ": end of stream (no writer)";
    dropped_bytes_ += assembler_.clear();
  }
  return r;
}

std::optional<AbsInfo> MemoryEventStream::abs_info(std::uint16_t code) {
  if (!open_) return std::nullopt;
  const auto it = abs_.find(code);
  if (it == abs_.end()) return std::nullopt;
  return it->second;
}

}  // namespace antiswing::evdev
