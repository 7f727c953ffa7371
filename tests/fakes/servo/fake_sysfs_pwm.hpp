#pragma once
// A fake /sys/class/pwm tree in a temporary directory: pwmchipN/{npwm, export, unexport}; writing
// a channel number to export creates pwmX/{period, duty_cycle, enable, polarity} (period 0, duty
// 0, disabled, "normal", like the kernel) after an optional delay, reproducing the udev race the
// driver must wait out (PLATFORM.md §1). read() gives the world what the servo would see.
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

namespace pointing::testing {

class FakeSysfsPwm {
 public:
  struct Channel {
    bool exported = false;
    std::int64_t period_ns = 0;
    std::int64_t duty_ns = 0;
    bool enabled = false;
    std::string polarity;
    // What a real PWM core would accept: period > 0 and duty <= period.
    bool valid() const noexcept { return period_ns > 0 && duty_ns >= 0 && duty_ns <= period_ns; }
  };

  // Creates <tmp>/pwmchip<chip> with `npwm` channels; export takes `export_delay_ms` to appear.
  explicit FakeSysfsPwm(unsigned chip = 0, unsigned npwm = 2, int export_delay_ms = 0);
  ~FakeSysfsPwm();
  FakeSysfsPwm(const FakeSysfsPwm&) = delete;
  FakeSysfsPwm& operator=(const FakeSysfsPwm&) = delete;

  const std::string& root() const noexcept { return root_; }  // pass as SysfsPwmConfig::root
  std::string chip_dir() const;
  Channel read(unsigned channel) const;
  // Pre-export a channel (the "already exported" case).
  void export_now(unsigned channel);

 private:
  void watch();
  unsigned chip_;
  unsigned npwm_;
  int export_delay_ms_;
  std::string root_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace pointing::testing
