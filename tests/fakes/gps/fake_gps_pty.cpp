#include "tests/fakes/gps/fake_gps_pty.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <system_error>

namespace pointing::fakes::gps {

FakeGpsPty::FakeGpsPty(FakeGpsPtyConfig config) : config_(std::move(config)), emitter_(config_.emitter) {
  open_pty();
}

FakeGpsPty::~FakeGpsPty() {
  hang_up();
  if (!config_.symlink_path.empty()) ::unlink(config_.symlink_path.c_str());
}

void FakeGpsPty::open_pty() {
  char name[128] = {};
  termios raw{};
  ::cfmakeraw(&raw);  // no CR/LF translation or echo: bytes pass as on a real UART
  if (::openpty(&master_fd_, &slave_fd_, name, &raw, nullptr) != 0) {
    throw std::system_error(errno, std::generic_category(), "openpty");
  }
  ::fcntl(master_fd_, F_SETFL, ::fcntl(master_fd_, F_GETFL) | O_NONBLOCK);
  slave_path_ = name;
  if (!config_.symlink_path.empty()) {
    const std::string tmp = config_.symlink_path + ".new";
    ::unlink(tmp.c_str());
    if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0 ||
        ::rename(tmp.c_str(), config_.symlink_path.c_str()) != 0) {
      throw std::system_error(errno, std::generic_category(), "symlink " + config_.symlink_path);
    }
  }
}

std::string FakeGpsPty::device_path() const {
  return config_.symlink_path.empty() ? slave_path_ : config_.symlink_path;
}

bool FakeGpsPty::emit(const FakeGpsState& state) { return write_raw(emitter_.burst(state)); }

bool FakeGpsPty::write_raw(const std::string& bytes) {
  if (master_fd_ < 0) {
    dropped_ += bytes.size();
    return false;
  }
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(master_fd_, bytes.data() + off, bytes.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EAGAIN: nobody reads, the PTY buffer is full
    off += static_cast<std::size_t>(n);
  }
  written_ += off;
  dropped_ += bytes.size() - off;
  return off == bytes.size();
}

void FakeGpsPty::hang_up() {
  if (slave_fd_ >= 0) ::close(slave_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
  slave_fd_ = -1;
  master_fd_ = -1;
}

void FakeGpsPty::reopen() {
  hang_up();
  open_pty();
}

}  // namespace pointing::fakes::gps
