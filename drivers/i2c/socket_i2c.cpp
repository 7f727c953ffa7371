#include "drivers/i2c/socket_i2c.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "daemon/common/mono_clock.hpp"
#include "drivers/i2c/socket_protocol.hpp"

namespace pointing::drivers::i2c {

Result<std::unique_ptr<SocketI2c>, OpenError> SocketI2c::connect(const std::string& path,
                                                                 SocketI2cOptions options) {
  std::unique_ptr<SocketI2c> bus(new SocketI2c(path, options));
  if (const int err = bus->open_socket(); err != 0) {
    return Unexpected{OpenError{I2cError::disconnected, err,
                                "cannot connect to I2C socket " + path + ": " + std::strerror(err)}};
  }
  return bus;
}

SocketI2c::~SocketI2c() { drop(); }

void SocketI2c::drop() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  in_.clear();
}

int SocketI2c::open_socket() {
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  if (path_.size() >= sizeof(sa.sun_path)) return ENAMETOOLONG;
  std::memcpy(sa.sun_path, path_.c_str(), path_.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return errno;
  // A Unix-domain connect completes or fails at once (EAGAIN when the backlog is full).
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof(sa)) < 0) {
    const int err = errno;
    ::close(fd);
    return err;
  }
  fd_ = fd;
  return 0;
}

I2cStatus SocketI2c::write_read(std::uint8_t addr7, std::span<const std::uint8_t> tx,
                                std::span<std::uint8_t> rx) {
  if (addr7 > 0x7F || tx.size() > kMaxTransferBytes || rx.size() > kMaxTransferBytes) {
    return i2c_fail(I2cError::bad_length, EINVAL);
  }
  const std::int64_t deadline_ns = mono_now_ns() + options_.timeout_ns;
  if (fd_ < 0) {
    if (const int err = open_socket(); err != 0) return i2c_fail(I2cError::disconnected, err);
    ++reconnects_;
  }
  const std::uint16_t seq = ++seq_;
  out_.clear();
  wire::encode_request(addr7, seq, tx, static_cast<std::uint16_t>(rx.size()), out_);

  auto wait_for = [&](short events) -> int {  // 0 ready, else errno-like
    const std::int64_t left_ns = deadline_ns - mono_now_ns();
    if (left_ns <= 0) return ETIMEDOUT;
    pollfd p{fd_, events, 0};
    const int ms = static_cast<int>(std::max<std::int64_t>(1, (left_ns + 999'999) / 1'000'000));
    const int rc = ::poll(&p, 1, ms);
    if (rc == 0) return ETIMEDOUT;
    if (rc < 0) return errno == EINTR ? 0 : errno;
    return 0;
  };

  std::size_t sent = 0;
  while (sent < out_.size()) {
    const ssize_t n = ::send(fd_, out_.data() + sent, out_.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      if (const int err = wait_for(POLLOUT); err != 0) {
        drop();
        return i2c_fail(err == ETIMEDOUT ? I2cError::timeout : I2cError::disconnected, err);
      }
      continue;
    }
    const int err = errno;
    drop();
    return i2c_fail(I2cError::disconnected, err);
  }

  wire::Response resp;
  std::uint8_t chunk[512];
  for (;;) {
    std::size_t used = 0;
    const wire::Parse p = wire::parse_response(in_, resp, used);
    if (p == wire::Parse::bad) {
      drop();
      return i2c_fail(I2cError::protocol, EPROTO);
    }
    if (p == wire::Parse::ok) {
      in_.erase(in_.begin(), in_.begin() + static_cast<std::ptrdiff_t>(used));
      break;
    }
    const ssize_t n = ::recv(fd_, chunk, sizeof(chunk), 0);
    if (n > 0) {
      in_.insert(in_.end(), chunk, chunk + n);
      continue;
    }
    if (n == 0) {
      drop();
      return i2c_fail(I2cError::disconnected, ECONNRESET);
    }
    if (errno == EAGAIN || errno == EINTR) {
      if (const int err = wait_for(POLLIN); err != 0) {
        drop();  // a late reply must not be read as the answer to the next request
        return i2c_fail(err == ETIMEDOUT ? I2cError::timeout : I2cError::disconnected, err);
      }
      continue;
    }
    const int err = errno;
    drop();
    return i2c_fail(I2cError::disconnected, err);
  }

  if (resp.seq != seq) {
    drop();
    return i2c_fail(I2cError::protocol, EPROTO);
  }
  if (resp.status != I2cError::none) return i2c_fail(resp.status, resp.sys_errno);
  if (resp.rx.size() != rx.size()) {
    drop();
    return i2c_fail(I2cError::protocol, EPROTO);
  }
  std::copy(resp.rx.begin(), resp.rx.end(), rx.begin());
  return {};
}

}  // namespace pointing::drivers::i2c
