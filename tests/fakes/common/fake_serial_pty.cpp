#include "tests/fakes/common/fake_serial_pty.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace pointing::fakes {

FakeSerialPty::FakeSerialPty(std::string symlink_path) : symlink_path_(std::move(symlink_path)) {
  open_pty();
}

FakeSerialPty::~FakeSerialPty() {
  hang_up();
  if (!symlink_path_.empty()) ::unlink(symlink_path_.c_str());
}

void FakeSerialPty::open_pty() {
  char name[128] = {};
  termios raw{};
  ::cfmakeraw(&raw);  // no CR/LF translation or echo: bytes pass as on a real UART
  if (::openpty(&master_fd_, &slave_fd_, name, &raw, nullptr) != 0) {
    throw std::system_error(errno, std::generic_category(), "openpty");
  }
  ::fcntl(master_fd_, F_SETFL, ::fcntl(master_fd_, F_GETFL) | O_NONBLOCK);
  slave_path_ = name;
  if (symlink_path_.empty()) return;
  const std::string tmp = symlink_path_ + ".new";
  ::unlink(tmp.c_str());
  if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0 || ::rename(tmp.c_str(), symlink_path_.c_str()) != 0) {
    throw std::system_error(errno, std::generic_category(), "symlink " + symlink_path_);
  }
}

bool FakeSerialPty::write(const std::string& bytes) {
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

void FakeSerialPty::hang_up() {
  if (slave_fd_ >= 0) ::close(slave_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
  slave_fd_ = -1;
  master_fd_ = -1;
}

void FakeSerialPty::reopen() {
  hang_up();
  open_pty();
}

}  // namespace pointing::fakes
