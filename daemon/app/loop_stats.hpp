#pragma once
// Timing statistics the RT loop keeps about itself without allocating: a ring of the last
// kWindow values per quantity; percentiles are computed over the window (nth_element on a
// preallocated scratch copy) once per publish, lifetime maxima and counts alongside.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

namespace pointing::app {

struct PercentileSummary {
  std::int64_t p50_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t max_ns = 0;       // over the window
  std::int64_t lifetime_max_ns = 0;
  std::uint64_t samples = 0;     // lifetime count
};

class WindowStats {
 public:
  static constexpr std::size_t kWindow = 2048;

  void add(std::int64_t value_ns) noexcept {
    ring_[next_] = value_ns;
    next_ = (next_ + 1) % kWindow;
    filled_ = std::min(filled_ + 1, kWindow);
    ++count_;
    lifetime_max_ = std::max(lifetime_max_, value_ns);
  }

  PercentileSummary summarise() noexcept {
    PercentileSummary s;
    s.samples = count_;
    s.lifetime_max_ns = lifetime_max_;
    if (filled_ == 0) return s;
    std::copy_n(ring_.begin(), filled_, scratch_.begin());
    auto begin = scratch_.begin();
    auto end = begin + static_cast<std::ptrdiff_t>(filled_);
    auto at = [&](double q) {
      auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(filled_ - 1) + 0.5);
      std::nth_element(begin, begin + k, end);
      return *(begin + k);
    };
    s.p50_ns = at(0.50);
    s.p99_ns = at(0.99);
    s.max_ns = *std::max_element(begin, end);
    return s;
  }

 private:
  std::array<std::int64_t, kWindow> ring_{};
  std::array<std::int64_t, kWindow> scratch_{};
  std::size_t next_ = 0;
  std::size_t filled_ = 0;
  std::uint64_t count_ = 0;
  std::int64_t lifetime_max_ = 0;
};

}  // namespace pointing::app
