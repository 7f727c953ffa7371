#pragma once
// The one clock every sample and tick is stamped with: CLOCK_MONOTONIC in nanoseconds.
// UTC is derived from it (daemon/sky/time_source), never the other way round.
#include <cstdint>
#include <ctime>

namespace pointing {

inline std::int64_t mono_now_ns() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

inline timespec ns_to_timespec(std::int64_t t_ns) noexcept {
  return timespec{static_cast<time_t>(t_ns / 1'000'000'000LL), static_cast<long>(t_ns % 1'000'000'000LL)};
}

constexpr double ns_to_s(std::int64_t t_ns) noexcept { return static_cast<double>(t_ns) * 1e-9; }
constexpr std::int64_t s_to_ns(double t_s) noexcept { return static_cast<std::int64_t>(t_s * 1e9); }

}  // namespace pointing
