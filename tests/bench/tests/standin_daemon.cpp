// A stand-in for pointingd, used ONLY by bench_harness_tests to prove the harness end to end (spawn
// with cwd = the run directory, arguments, device paths, status socket, SIGTERM, rusage). It is not
// the daemon and never flies the gimbal. It answers {"cmd":"status"} with fixed loop timing and
// reports as faults.bench_standin.missing any device path config/bench.toml names that is absent.
// {"cmd":"calibrate"} is acknowledged and reported finished at once (calibration_service.last_result
// "ok: stand-in"), so the harness's pre-flight phase can be tested without the real fit.
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {
std::atomic<bool> g_stop{false};
void on_term(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  std::string socket_path;
  int configs = 0;
  bool paper = false;
  for (int i = 1; i + 1 < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--socket") socket_path = argv[i + 1];
    if (a == "--config") {
      ++configs;
      std::ifstream f(argv[i + 1]);
      std::stringstream ss;
      ss << f.rdbuf();
      if (ss.str().find("algorithms = \"paper\"") != std::string::npos) paper = true;
    }
  }
  if (socket_path.empty() || configs < 2) return 3;
  ::signal(SIGTERM, on_term);
  int missing = 0;
  for (const char* p : {"dev/i2c.sock", "dev/ttyDXL", "dev/ttyGPS", "sys/class/pwm/pwmchip0/export"}) {
    if (!std::filesystem::exists(p)) ++missing;
  }
  const int lfd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, socket_path.c_str(), sizeof(addr.sun_path) - 1);
  ::unlink(socket_path.c_str());
  if (::bind(lfd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(lfd, 4) != 0) return 4;
  std::vector<char> ballast(8 << 20, 1);  // 8 MiB touched: the harness must see it in peak RSS
  bool calibrated = false;
  while (!g_stop) {
    pollfd p{lfd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const int c = ::accept(lfd, nullptr, nullptr);
    if (c < 0) continue;
    char buf[512];
    const ssize_t n = ::read(c, buf, sizeof(buf));
    if (n > 0) {
      if (std::string(buf, static_cast<std::size_t>(n)).find("\"calibrate\"") != std::string::npos)
        calibrated = true;
      char reply[768];
      std::snprintf(
          reply, sizeof(reply),
          "{\"ok\":true,\"algorithms\":\"%s\",\"loop\":{\"period\":{\"p50_us\":5000,\"p99_us\":5123.5,"
          "\"max_us\":6000},\"latency\":{\"p99_us\":321}},\"faults\":{\"bench_standin\":{\"missing\":%d},"
          "\"status_socket\":{\"requests\":%zd}},\"calibration_service\":{\"active\":false,"
          "\"last_result\":%s}}\n",
          paper ? "paper" : "ours", missing, n, calibrated ? "\"ok: stand-in\"" : "null");
      (void)::write(c, reply, std::strlen(reply));
    }
    ::close(c);
  }
  ::close(lfd);
  return ballast[0] == 1 ? 0 : 5;
}
