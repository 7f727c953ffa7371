#pragma once
// Exponential reconnect delay: initial, 2x, 4x ... capped at max; reset() after a good link.
#include <algorithm>
#include <chrono>

#include "drivers/gps/gps_config.hpp"

namespace pointing::drivers::gps {

class ReconnectBackoff {
 public:
  explicit ReconnectBackoff(Backoff cfg) : cfg_(cfg), next_(cfg.initial) {}
  std::chrono::milliseconds next() {
    const auto d = next_;
    next_ = std::min(next_ * 2, cfg_.max);
    return d;
  }
  void reset() { next_ = cfg_.initial; }

 private:
  Backoff cfg_;
  std::chrono::milliseconds next_;
};

}  // namespace pointing::drivers::gps
