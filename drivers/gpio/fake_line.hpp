#pragma once
// Test/bench implementation of the line interface: records every level written (with its
// monotonic time) so a test can check ordering against bus traffic, and can be told to fail.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

#include "daemon/common/mono_clock.hpp"
#include "drivers/gpio/line.hpp"

namespace pointing::drivers::gpio {

class FakeOutputLine final : public OutputLine {
 public:
  struct Edge {
    std::int64_t t_mono_ns;
    bool active;
  };
  Result<void, GpioError> set_active(bool active) noexcept override {
    if (fail_.load()) {
      return Unexpected{GpioError::io_error};
    }
    std::lock_guard lock(mutex_);
    last_ = active;
    edges_.push_back({mono_now_ns(), active});
    return {};
  }
  bool last_set_active() const noexcept override {
    std::lock_guard lock(mutex_);
    return last_;
  }
  std::vector<Edge> edges() const {
    std::lock_guard lock(mutex_);
    return edges_;
  }
  void set_fail(bool fail) noexcept { fail_ = fail; }

 private:
  mutable std::mutex mutex_;
  bool last_ = false;
  std::vector<Edge> edges_;
  std::atomic<bool> fail_{false};
};

class FakeInputLine final : public InputLine {
 public:
  Result<bool, GpioError> read_active() noexcept override {
    if (fail_.load()) {
      return Unexpected{GpioError::io_error};
    }
    return level_.load();
  }
  void drive(bool active) noexcept { level_ = active; }
  void set_fail(bool fail) noexcept { fail_ = fail; }

 private:
  std::atomic<bool> level_{false};
  std::atomic<bool> fail_{false};
};

}  // namespace pointing::drivers::gpio
