// pointingd: the flight daemon. See --help.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "daemon/app/daemon.hpp"
#include "daemon/app/version.hpp"
#include "daemon/config/load_config.hpp"

namespace {

constexpr const char* kUsage =
    "usage: pointingd --config FILE [--config OVERLAY...] [--socket PATH] [--log-dir DIR] [--state-dir DIR]\n"
    "       pointingd --check-config FILE\n"
    "       pointingd --version | --help\n"
    "\n"
    "Points and stabilises a 2-axis balloon gimbal (see README.md).\n"
    "  --config FILE       TOML configuration (config/pointingd.toml on the Pi); repeat it to\n"
    "                      overlay files: later ones merge over earlier ones, table by table\n"
    "  --socket PATH       status socket path (overrides daemon.socket_path)\n"
    "  --log-dir DIR       telemetry directory (overrides daemon.log_dir)\n"
    "  --state-dir DIR     calibration/state directory (overrides daemon.state_dir)\n"
    "  --check-config FILE validate FILE, print every problem, exit 0 if valid, 1 if not\n";

struct Options {
  std::vector<std::string> configs;
  std::string socket, log_dir, state_dir, check;
  bool version = false, help = false;
};

bool parse(int argc, char** argv, Options& o, std::string& error) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](std::string& into) {
      if (i + 1 >= argc) {
        error = a + " needs a value";
        return false;
      }
      into = argv[++i];
      return true;
    };
    if (a == "--config") {
      std::string file;
      if (!value(file)) return false;
      o.configs.push_back(file);
    }
    else if (a == "--socket") { if (!value(o.socket)) return false; }
    else if (a == "--log-dir") { if (!value(o.log_dir)) return false; }
    else if (a == "--state-dir") { if (!value(o.state_dir)) return false; }
    else if (a == "--check-config") { if (!value(o.check)) return false; }
    else if (a == "--version") o.version = true;
    else if (a == "--help" || a == "-h") o.help = true;
    else {
      error = "unknown option " + a;
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("pointingd");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  Options o;
  std::string error;
  if (!parse(argc, argv, o, error)) {
    std::fprintf(stderr, "pointingd: %s\n%s", error.c_str(), kUsage);
    return 2;
  }
  if (o.help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (o.version) {
    std::printf("pointingd %s\n", pointing::kVersion);
    return 0;
  }
  if (!o.check.empty()) {
    auto cfg = pointing::config::load_config(o.check);
    if (!cfg) {
      std::fprintf(stderr, "%s", cfg.error().c_str());
      return 1;
    }
    std::printf("%s: valid\n", o.check.c_str());
    return 0;
  }
  if (o.configs.empty()) {
    std::fprintf(stderr, "pointingd: --config FILE is required\n%s", kUsage);
    return 2;
  }
  auto cfg = pointing::config::load_config(o.configs);
  if (!cfg) {
    spdlog::error("invalid configuration:\n{}", cfg.error());
    return 1;
  }
  if (!o.socket.empty()) cfg->daemon.socket_path = o.socket;
  if (!o.log_dir.empty()) cfg->daemon.log_dir = o.log_dir;
  if (!o.state_dir.empty()) cfg->daemon.state_dir = o.state_dir;
  try {
    pointing::app::Daemon daemon(std::move(*cfg));
    return daemon.run();
  } catch (const std::exception& e) {
    spdlog::critical("fatal: {}", e.what());
    return 1;
  }
}
