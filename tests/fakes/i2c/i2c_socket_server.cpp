#include "tests/fakes/i2c/i2c_socket_server.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "drivers/i2c/socket_protocol.hpp"

namespace pointing::fakes::i2c {

namespace wire = drivers::i2c::wire;
using drivers::i2c::I2cError;

I2cSocketServer::I2cSocketServer(std::string path, drivers::i2c::I2cBus& backend)
    : path_(std::move(path)), backend_(backend) {
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  if (path_.size() >= sizeof(sa.sun_path)) throw std::runtime_error("i2c socket path too long: " + path_);
  std::memcpy(sa.sun_path, path_.c_str(), path_.size() + 1);
  ::unlink(path_.c_str());
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (listen_fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&sa), sizeof(sa)) < 0 ||
      ::listen(listen_fd_, 8) < 0) {
    const int err = errno;
    ::close(listen_fd_);
    throw std::runtime_error("cannot listen on " + path_ + ": " + std::strerror(err));
  }
}

I2cSocketServer::~I2cSocketServer() {
  stop();
  for (auto& c : clients_) ::close(c.fd);
  if (listen_fd_ >= 0) ::close(listen_fd_);
  ::unlink(path_.c_str());
}

void I2cSocketServer::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load()) poll_once(20);
  });
}

void I2cSocketServer::stop() {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
}

I2cSocketServerStats I2cSocketServer::stats() const {
  std::lock_guard lk(stats_m_);
  return stats_;
}

void I2cSocketServer::poll_once(int timeout_ms) {
  std::vector<pollfd> fds;
  fds.push_back({listen_fd_, POLLIN, 0});
  for (const auto& c : clients_) fds.push_back({c.fd, POLLIN, 0});
  if (::poll(fds.data(), fds.size(), timeout_ms) <= 0) return;

  // Serve existing clients first (indices match fds[1..]); drop the ones that failed.
  std::vector<Client> kept;
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    Client& c = clients_[i];
    const short rev = fds[i + 1].revents;
    bool keep = true;
    if (rev & (POLLIN | POLLHUP | POLLERR)) keep = serve_client(c);
    if (keep) {
      kept.push_back(std::move(c));
    } else {
      ::close(c.fd);
      std::lock_guard lk(stats_m_);
      ++stats_.disconnects;
    }
  }
  clients_ = std::move(kept);

  if (fds[0].revents & POLLIN) {
    for (;;) {
      const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
      if (fd < 0) break;
      clients_.push_back(Client{fd, {}});
      std::lock_guard lk(stats_m_);
      ++stats_.clients_accepted;
    }
  }
}

bool I2cSocketServer::serve_client(Client& c) {
  std::uint8_t chunk[1024];
  for (;;) {
    const ssize_t n = ::recv(c.fd, chunk, sizeof(chunk), 0);
    if (n > 0) {
      c.in.insert(c.in.end(), chunk, chunk + n);
      continue;
    }
    if (n == 0) return false;  // peer closed
    if (errno == EAGAIN || errno == EINTR) break;
    return false;
  }
  std::vector<std::uint8_t> out;
  for (;;) {
    wire::Request req;
    std::size_t used = 0;
    const wire::Parse p = wire::parse_request(c.in, req, used);
    if (p == wire::Parse::need_more) break;
    if (p == wire::Parse::bad) {
      std::lock_guard lk(stats_m_);
      ++stats_.frames_bad;
      return false;
    }
    c.in.erase(c.in.begin(), c.in.begin() + static_cast<std::ptrdiff_t>(used));
    wire::Response resp;
    resp.seq = req.seq;
    std::vector<std::uint8_t> rx(req.rx_len);
    const auto st = backend_.write_read(req.addr7, req.tx, rx);
    if (st) {
      resp.rx = std::move(rx);
    } else {
      resp.status = st.error().error;
      resp.sys_errno = st.error().sys_errno;
    }
    out.clear();
    wire::encode_response(resp, out);
    if (const std::int64_t d = delay_ns_.load(); d > 0) {
      ::usleep(static_cast<useconds_t>(d / 1000));
    }
    std::size_t sent = 0;
    while (sent < out.size()) {
      const ssize_t n = ::send(c.fd, out.data() + sent, out.size() - sent, MSG_NOSIGNAL);
      if (n > 0) {
        sent += static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else if (n < 0 && errno == EAGAIN) {
        pollfd pf{c.fd, POLLOUT, 0};
        if (::poll(&pf, 1, 100) <= 0) return false;
      } else {
        return false;
      }
    }
    std::lock_guard lk(stats_m_);
    ++stats_.frames_ok;
  }
  return true;
}

}  // namespace pointing::fakes::i2c
