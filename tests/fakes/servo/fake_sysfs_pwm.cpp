#include "tests/fakes/servo/fake_sysfs_pwm.hpp"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pointing::testing {

namespace fs = std::filesystem;

namespace {

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::trunc);
  f << text;
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::int64_t read_int(const fs::path& p) {
  const std::string s = read_file(p);
  return s.empty() ? 0 : std::strtoll(s.c_str(), nullptr, 10);
}

}  // namespace

FakeSysfsPwm::FakeSysfsPwm(unsigned chip, unsigned npwm, int export_delay_ms)
    : chip_(chip), npwm_(npwm), export_delay_ms_(export_delay_ms) {
  std::string tmpl = (fs::temp_directory_path() / "fake_pwm_XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw std::runtime_error("FakeSysfsPwm: mkdtemp failed");
  }
  root_ = tmpl;
  fs::create_directories(chip_dir());
  write_file(fs::path(chip_dir()) / "npwm", std::to_string(npwm) + "\n");
  write_file(fs::path(chip_dir()) / "export", "");
  write_file(fs::path(chip_dir()) / "unexport", "");
  thread_ = std::thread([this] { watch(); });
}

FakeSysfsPwm::~FakeSysfsPwm() {
  running_ = false;
  if (thread_.joinable()) {
    thread_.join();
  }
  std::error_code ec;
  fs::remove_all(root_, ec);
}

std::string FakeSysfsPwm::chip_dir() const { return root_ + "/pwmchip" + std::to_string(chip_); }

void FakeSysfsPwm::export_now(unsigned channel) {
  const fs::path dir = fs::path(chip_dir()) / ("pwm" + std::to_string(channel));
  if (channel >= npwm_ || fs::exists(dir)) {
    return;
  }
  // Attributes first, directory renamed into place last: a reader never sees half a channel.
  const fs::path tmp = fs::path(chip_dir()) / (".pwm" + std::to_string(channel));
  fs::create_directories(tmp);
  write_file(tmp / "period", "0\n");
  write_file(tmp / "duty_cycle", "0\n");
  write_file(tmp / "enable", "0\n");
  write_file(tmp / "polarity", "normal\n");
  fs::rename(tmp, dir);
}

void FakeSysfsPwm::watch() {
  const fs::path exp = fs::path(chip_dir()) / "export";
  while (running_) {
    const std::string s = read_file(exp);
    if (!s.empty() && s.find('\n') != std::string::npos) {
      write_file(exp, "");
      const long ch = std::strtol(s.c_str(), nullptr, 10);
      if (export_delay_ms_ > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(export_delay_ms_));
      }
      if (ch >= 0) {
        export_now(static_cast<unsigned>(ch));
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

FakeSysfsPwm::Channel FakeSysfsPwm::read(unsigned channel) const {
  Channel c;
  const fs::path dir = fs::path(chip_dir()) / ("pwm" + std::to_string(channel));
  if (!fs::exists(dir)) {
    return c;
  }
  c.exported = true;
  c.period_ns = read_int(dir / "period");
  c.duty_ns = read_int(dir / "duty_cycle");
  c.enabled = read_int(dir / "enable") != 0;
  const std::string pol = read_file(dir / "polarity");
  c.polarity = pol.substr(0, pol.find('\n'));
  return c;
}

}  // namespace pointing::testing
