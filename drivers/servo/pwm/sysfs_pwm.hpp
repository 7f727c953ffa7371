#pragma once
// One Linux sysfs PWM channel (HARDWARE.md §7.3, PLATFORM.md §1 "Hardware PWM"):
// <root>/pwmchipN/export ← channel, then pwmX/period, duty_cycle (ns), enable. The root is
// configurable so tests and the bench point it at a fake tree (tests/fakes/servo).
//
// Opening (start-up) exports the channel, tolerating an already-exported one, and waits for
// pwmX/period to appear and become writable (udev chgrps it asynchronously after export), then
// writes period before duty (the PWM core rejects duty > period and period 0). The attribute fds
// stay open, so each later update is one small write() — nothing on the I/O path walks paths.
#include <cstdint>
#include <string>

#include "daemon/common/result.hpp"

namespace pointing::drivers::pwm {

enum class PwmError : std::uint8_t { io_error = 1, invalid_value = 2, closed = 3 };
const char* to_string(PwmError e) noexcept;

struct SysfsPwmConfig {
  std::string root = "/sys/class/pwm";
  unsigned chip = 0;                    // pwmchipN (Pi 4: 0; Pi 5: 2 — PLATFORM.md §1)
  unsigned channel = 0;                 // pwmX
  std::int64_t period_ns = 20'000'000;  // 50 Hz analog-servo frame (HARDWARE.md §7.1)
  std::int64_t export_wait_ns = 2'000'000'000;
};

class SysfsPwm {
 public:
  static Result<SysfsPwm, std::string> open(const SysfsPwmConfig& config);
  SysfsPwm(SysfsPwm&& other) noexcept;
  SysfsPwm& operator=(SysfsPwm&& other) noexcept;
  SysfsPwm(const SysfsPwm&) = delete;
  SysfsPwm& operator=(const SysfsPwm&) = delete;
  ~SysfsPwm();  // disables the output

  Result<void, PwmError> set_duty_ns(std::int64_t duty_ns) noexcept;  // 0 ≤ duty ≤ period
  Result<void, PwmError> set_enabled(bool on) noexcept;
  std::int64_t period_ns() const noexcept { return period_ns_; }
  std::int64_t duty_ns() const noexcept { return duty_ns_; }
  bool enabled() const noexcept { return enabled_; }
  const std::string& channel_dir() const noexcept { return dir_; }

 private:
  SysfsPwm() = default;
  void close_fds() noexcept;
  std::string dir_;
  int period_fd_ = -1;
  int duty_fd_ = -1;
  int enable_fd_ = -1;
  std::int64_t period_ns_ = 0;
  std::int64_t duty_ns_ = 0;
  bool enabled_ = false;
};

}  // namespace pointing::drivers::pwm
