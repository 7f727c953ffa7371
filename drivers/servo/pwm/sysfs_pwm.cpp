#include "drivers/servo/pwm/sysfs_pwm.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <thread>
#include <utility>

#include "daemon/common/mono_clock.hpp"

namespace pointing::drivers::pwm {

const char* to_string(PwmError e) noexcept {
  switch (e) {
    case PwmError::io_error:
      return "sysfs write failed";
    case PwmError::invalid_value:
      return "value out of range";
    case PwmError::closed:
      return "channel closed";
  }
  return "unknown PWM error";
}

namespace {

// One write of "<value>\n" at offset 0: sysfs attributes take a whole value per write. The
// trailing newline also ends the value when the file is a regular file (the fake tree).
bool write_value(int fd, std::int64_t value) noexcept {
  char buf[24];
  const int n = std::snprintf(buf, sizeof buf, "%lld\n", static_cast<long long>(value));
  return n > 0 && ::pwrite(fd, buf, static_cast<std::size_t>(n), 0) == n;
}

bool write_path(const std::string& path, const char* text, int* err) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    *err = errno;
    return false;
  }
  const auto len = static_cast<ssize_t>(std::strlen(text));
  const bool ok = ::pwrite(fd, text, static_cast<std::size_t>(len), 0) == len;
  *err = ok ? 0 : errno;
  ::close(fd);
  return ok;
}

std::int64_t read_value(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return -1;
  }
  char buf[32] = {};
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  return n > 0 ? std::strtoll(buf, nullptr, 10) : -1;
}

}  // namespace

Result<SysfsPwm, std::string> SysfsPwm::open(const SysfsPwmConfig& c) {
  const std::string chip_dir = c.root + "/pwmchip" + std::to_string(c.chip);
  const std::string where = "PWM " + chip_dir + " channel " + std::to_string(c.channel);
  if (c.period_ns <= 0) {
    return Unexpected{where + ": period_ns must be > 0"};
  }
  if (::access(chip_dir.c_str(), F_OK) != 0) {
    return Unexpected{where + ": no such PWM chip (is the pwm overlay loaded?)"};
  }
  SysfsPwm p;
  p.dir_ = chip_dir + "/pwm" + std::to_string(c.channel);
  const std::string period_path = p.dir_ + "/period";
  int err = 0;
  if (::access(p.dir_.c_str(), F_OK) != 0) {
    const std::string ch = std::to_string(c.channel) + "\n";
    // EBUSY: exported meanwhile by someone else — fine, we wait for the directory below.
    if (!write_path(chip_dir + "/export", ch.c_str(), &err) && err != EBUSY) {
      return Unexpected{where + ": export failed: " + std::strerror(err)};
    }
  }
  // Wait until the attribute exists and is writable by us (udev race, PLATFORM.md §1).
  const std::int64_t deadline_ns = mono_now_ns() + c.export_wait_ns;
  while (::access(period_path.c_str(), W_OK) != 0) {
    if (mono_now_ns() > deadline_ns) {
      return Unexpected{where + ": " + period_path + " did not become writable"};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  p.period_fd_ = ::open(period_path.c_str(), O_WRONLY | O_CLOEXEC);
  p.duty_fd_ = ::open((p.dir_ + "/duty_cycle").c_str(), O_WRONLY | O_CLOEXEC);
  p.enable_fd_ = ::open((p.dir_ + "/enable").c_str(), O_WRONLY | O_CLOEXEC);
  if (p.period_fd_ < 0 || p.duty_fd_ < 0 || p.enable_fd_ < 0) {
    return Unexpected{where + ": cannot open period/duty_cycle/enable: " + std::strerror(errno)};
  }
  // Ordering (HARDWARE.md §7.3): disable; lower duty before changing the period (only legal once
  // the period is non-zero); period; polarity while disabled; duty 0.
  write_value(p.enable_fd_, 0);
  if (read_value(period_path) > 0) {
    write_value(p.duty_fd_, 0);
  }
  if (!write_value(p.period_fd_, c.period_ns)) {
    return Unexpected{where + ": writing period " + std::to_string(c.period_ns) +
                      " ns failed: " + std::strerror(errno)};
  }
  // Not every chip supports polarity; "normal" is the reset value, so a refusal is harmless.
  write_path(p.dir_ + "/polarity", "normal\n", &err);
  if (!write_value(p.duty_fd_, 0)) {
    return Unexpected{where + ": writing duty_cycle failed: " + std::strerror(errno)};
  }
  p.period_ns_ = c.period_ns;
  return p;
}

SysfsPwm::SysfsPwm(SysfsPwm&& o) noexcept { *this = std::move(o); }

SysfsPwm& SysfsPwm::operator=(SysfsPwm&& o) noexcept {
  if (this != &o) {
    close_fds();
    dir_ = std::move(o.dir_);
    period_fd_ = std::exchange(o.period_fd_, -1);
    duty_fd_ = std::exchange(o.duty_fd_, -1);
    enable_fd_ = std::exchange(o.enable_fd_, -1);
    period_ns_ = o.period_ns_;
    duty_ns_ = o.duty_ns_;
    enabled_ = o.enabled_;
  }
  return *this;
}

SysfsPwm::~SysfsPwm() {
  if (enable_fd_ >= 0) {
    write_value(enable_fd_, 0);  // disable on shutdown
  }
  close_fds();
}

void SysfsPwm::close_fds() noexcept {
  for (int* fd : {&period_fd_, &duty_fd_, &enable_fd_}) {
    if (*fd >= 0) {
      ::close(*fd);
      *fd = -1;
    }
  }
}

Result<void, PwmError> SysfsPwm::set_duty_ns(std::int64_t duty_ns) noexcept {
  if (duty_fd_ < 0) {
    return Unexpected{PwmError::closed};
  }
  if (duty_ns < 0 || duty_ns > period_ns_) {
    return Unexpected{PwmError::invalid_value};
  }
  if (!write_value(duty_fd_, duty_ns)) {
    return Unexpected{PwmError::io_error};
  }
  duty_ns_ = duty_ns;
  return {};
}

Result<void, PwmError> SysfsPwm::set_enabled(bool on) noexcept {
  if (enable_fd_ < 0) {
    return Unexpected{PwmError::closed};
  }
  if (!write_value(enable_fd_, on ? 1 : 0)) {
    return Unexpected{PwmError::io_error};
  }
  enabled_ = on;
  return {};
}

}  // namespace pointing::drivers::pwm
