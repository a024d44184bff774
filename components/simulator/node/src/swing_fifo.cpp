#include "swing_fifo.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "antiswing/evdev/input_event.hpp"

namespace antiswing::sim {

void visit_config(config::Visitor& v, SwingFifoConfig& c) {
  config::field(
      v, "path", c.path,
      "FIFO the pot readings are also written to as input_event frames (evdev path in simulation); empty: off");
}

SwingFifoWriter::SwingFifoWriter(std::string path) : path_(std::move(path)) {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) {
    if (errno != ENOENT || ::mkfifo(path_.c_str(), 0660) != 0)
      throw std::runtime_error("swing_fifo.path " + path_ + ": cannot create the FIFO: " + std::strerror(errno));
  } else if (!S_ISFIFO(st.st_mode)) {
    throw std::runtime_error("swing_fifo.path " + path_ + ": exists and is not a FIFO");
  }
  std::signal(SIGPIPE, SIG_IGN);
}

SwingFifoWriter::~SwingFifoWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void SwingFifoWriter::write(std::int64_t t_ns, std::int32_t x, std::int32_t y) {
  if (fd_ < 0) fd_ = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);  // ENXIO: no reader yet
  if (fd_ < 0) {
    ++dropped_;
    return;
  }
  const evdev::InputEvent f[3] = {{t_ns, evdev::kEvAbs, evdev::kAbsX, x},
                                  {t_ns, evdev::kEvAbs, evdev::kAbsY, y},
                                  {t_ns, evdev::kEvSyn, evdev::kSynReport, 0}};
  const auto bytes = evdev::encode_events(f);
  const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  if (n == static_cast<ssize_t>(bytes.size())) {
    ++written_;
    return;
  }
  ++dropped_;
  if (n < 0 && errno != EAGAIN) {  // EPIPE: the reader went away; reopen at the next frame
    ::close(fd_);
    fd_ = -1;
  }
}

}  // namespace antiswing::sim
