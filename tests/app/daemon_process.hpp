#pragma once
// Runs the real pointingd binary as a child process for end-to-end tests: its own temp
// directory, config, status socket and (optionally) a NOTIFY_SOCKET; talks to it over the socket.
#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace pointing::testing {

inline std::string bin_dir() {
  const char* d = std::getenv("POINTING_BIN_DIR");
  return d ? d : "build/bin";
}

inline std::filesystem::path make_temp_dir() {
  std::string tmpl = "/tmp/pointingd-test-XXXXXX";
  char* p = ::mkdtemp(tmpl.data());
  return p ? std::filesystem::path(p) : std::filesystem::path("/tmp");
}

// A connected client of the status socket.
class StatusClient {
 public:
  explicit StatusClient(const std::string& path) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
    timeval tv{3, 0};
    if (fd_ >= 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  }
  ~StatusClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool connected() const { return fd_ >= 0; }
  bool send_raw(const std::string& bytes) {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(bytes.size());
  }
  // Next reply line, or nullopt on EOF/timeout.
  std::optional<std::string> read_line() {
    for (;;) {
      auto pos = buffer_.find('\n');
      if (pos != std::string::npos) {
        std::string line = buffer_.substr(0, pos);
        buffer_.erase(0, pos + 1);
        return line;
      }
      char buf[4096];
      ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
      if (n <= 0) return std::nullopt;
      buffer_.append(buf, static_cast<std::size_t>(n));
    }
  }
  std::optional<nlohmann::json> request(const nlohmann::json& req) {
    if (!send_raw(req.dump() + "\n")) return std::nullopt;
    auto line = read_line();
    if (!line) return std::nullopt;
    auto j = nlohmann::json::parse(*line, nullptr, false);
    if (j.is_discarded()) return std::nullopt;
    return j;
  }
  // True once the peer has closed the connection (EOF).
  bool closed_by_peer() {
    char c;
    return ::recv(fd_, &c, 1, 0) == 0;
  }

 private:
  int fd_ = -1;
  std::string buffer_;
};

class DaemonProcess {
 public:
  // extra_toml is appended to a minimal [daemon] section pointing the socket into the temp dir.
  explicit DaemonProcess(const std::string& daemon_keys = "", const std::string& extra_toml = "",
                         std::vector<std::string> env = {})
      : dir_(make_temp_dir()) {
    socket_ = (dir_ / "status.sock").string();
    config_ = (dir_ / "pointingd.toml").string();
    std::ofstream(config_) << "[daemon]\nlock_memory = false\n" << daemon_keys << "\n" << extra_toml;
    stderr_path_ = (dir_ / "stderr.log").string();
    pid_ = ::fork();
    if (pid_ == 0) {
      for (const auto& e : env) ::putenv(const_cast<char*>(e.c_str()));
      int fd = ::open(stderr_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 2);
      const std::string exe = bin_dir() + "/pointingd";
      ::execl(exe.c_str(), exe.c_str(), "--config", config_.c_str(), "--socket", socket_.c_str(), "--log-dir",
              (dir_ / "logs").c_str(), "--state-dir", (dir_ / "state").c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~DaemonProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      int st;
      ::waitpid(pid_, &st, 0);
    }
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  const std::string& socket_path() const { return socket_; }
  const std::filesystem::path& dir() const { return dir_; }
  pid_t pid() const { return pid_; }

  // Waits until the socket answers a status request; returns the time it took.
  std::optional<std::chrono::milliseconds> wait_ready(std::chrono::milliseconds limit) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < limit) {
      StatusClient c(socket_);
      if (c.connected() && c.request({{"cmd", "status"}})) {
        return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return std::nullopt;
  }
  nlohmann::json status() {
    StatusClient c(socket_);
    auto r = c.request({{"cmd", "status"}});
    return r ? *r : nlohmann::json();
  }
  // Sends sig and waits up to limit for exit; returns the exit status (or nullopt on timeout).
  std::optional<int> signal_and_wait(int sig, std::chrono::milliseconds limit) {
    ::kill(pid_, sig);
    return wait_exit(limit);
  }
  std::optional<int> wait_exit(std::chrono::milliseconds limit) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < limit) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return std::nullopt;
  }
  std::string stderr_text() const {
    std::ifstream f(stderr_path_);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }

 private:
  std::filesystem::path dir_;
  std::string socket_, config_, stderr_path_;
  pid_t pid_ = -1;
  bool exited_ = false;
};

// Runs a command, returns {exit code, stdout+stderr}.
inline std::pair<int, std::string> run_command(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, ""};
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof(buf), p)) out.append(buf, n);
  int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

}  // namespace pointing::testing
