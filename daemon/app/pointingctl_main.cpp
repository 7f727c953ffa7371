// pointingctl: talks to a running pointingd over its status socket, and runs the offline tools.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace {

constexpr const char* kUsage =
    "usage: pointingctl [--socket PATH] status [--watch [SECONDS]]\n"
    "       pointingctl [--socket PATH] stow | hold | resume | calibrate\n"
    "       pointingctl [--socket PATH] target AZ_DEG EL_DEG\n"
    "       pointingctl [--socket PATH] raw JSON\n";

constexpr const char* kDefaultSocket = "/run/pointingd/status.sock";

// One request, one reply line. Returns false with a message naming the socket on failure.
bool request(const std::string& socket_path, const std::string& line, std::string& reply, std::string& error) {
  int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_path.size() >= sizeof(addr.sun_path)) {
    error = "socket path too long: " + socket_path;
    ::close(fd);
    return false;
  }
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size() + 1);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    error = "pointingd is not running (cannot connect to " + socket_path + ": " + std::strerror(errno) + ")";
    ::close(fd);
    return false;
  }
  timeval tv{5, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  std::string out = line + "\n";
  if (::send(fd, out.data(), out.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(out.size())) {
    error = "cannot send to " + socket_path;
    ::close(fd);
    return false;
  }
  reply.clear();
  char buf[4096];
  while (reply.find('\n') == std::string::npos) {
    ssize_t n = ::recv(fd, buf, sizeof(buf), 0);
    if (n <= 0) {
      error = "no reply from pointingd on " + socket_path;
      ::close(fd);
      return false;
    }
    reply.append(buf, static_cast<std::size_t>(n));
  }
  reply.resize(reply.find('\n'));
  ::close(fd);
  return true;
}

int send_and_print(const std::string& socket, const nlohmann::json& req, bool pretty) {
  std::string reply, error;
  if (!request(socket, req.dump(), reply, error)) {
    std::fprintf(stderr, "pointingctl: %s\n", error.c_str());
    return 1;
  }
  auto j = nlohmann::json::parse(reply, nullptr, false);
  if (j.is_discarded()) {
    std::fprintf(stderr, "pointingctl: bad reply: %s\n", reply.c_str());
    return 1;
  }
  std::cout << (pretty ? j.dump(2) : j.dump()) << std::endl;
  return j.value("ok", false) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string socket = kDefaultSocket;
  if (args.size() >= 2 && args[0] == "--socket") {
    socket = args[1];
    args.erase(args.begin(), args.begin() + 2);
  }
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  const std::string verb = args[0];
  if (verb == "status") {
    if (args.size() >= 2 && args[1] == "--watch") {
      double every_s = args.size() >= 3 ? std::stod(args[2]) : 1.0;
      for (;;) {
        std::cout << "\033[H\033[2J";
        if (send_and_print(socket, {{"cmd", "status"}}, true) != 0) return 1;
        std::this_thread::sleep_for(std::chrono::duration<double>(every_s));
      }
    }
    return send_and_print(socket, {{"cmd", "status"}}, true);
  }
  if (verb == "stow" || verb == "hold" || verb == "resume" || verb == "calibrate" || verb == "ping") {
    return send_and_print(socket, {{"cmd", verb}}, false);
  }
  if (verb == "target" && args.size() == 3) {
    try {
      return send_and_print(socket, {{"cmd", "target"}, {"az_deg", std::stod(args[1])}, {"el_deg", std::stod(args[2])}},
                            false);
    } catch (const std::exception&) {
      std::fprintf(stderr, "pointingctl: target needs two numbers: AZ_DEG EL_DEG\n");
      return 2;
    }
  }
  if (verb == "raw" && args.size() == 2) {
    std::string reply, error;
    if (!request(socket, args[1], reply, error)) {
      std::fprintf(stderr, "pointingctl: %s\n", error.c_str());
      return 1;
    }
    std::cout << reply << std::endl;
    return 0;
  }
  std::fprintf(stderr, "pointingctl: unknown command '%s'\n%s", verb.c_str(), kUsage);
  return 2;
}
