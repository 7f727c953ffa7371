#pragma once
// A clock tests advance by hand, shared by a driver and the fakes it talks to, so data-ready
// timing is deterministic.
#include <atomic>
#include <cstdint>

namespace pointing::fakes::i2c {

class ManualClock {
 public:
  explicit ManualClock(std::int64_t start_ns = 1'000'000'000) : t_ns_(start_ns) {}
  std::int64_t now() const { return t_ns_.load(); }
  void advance_ns(std::int64_t dt_ns) { t_ns_ += dt_ns; }
  void advance_ms(double dt_ms) { t_ns_ += static_cast<std::int64_t>(dt_ms * 1e6); }
  // A callable for ClockFn / FakeClockFn parameters.
  auto fn() const {
    return [this] { return now(); };
  }

 private:
  std::atomic<std::int64_t> t_ns_;
};

}  // namespace pointing::fakes::i2c
