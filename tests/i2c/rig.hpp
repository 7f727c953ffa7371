#pragma once
// Test rig: one manual clock shared by a driver and the fake chips on an in-process bus.
#include <cstdint>
#include <optional>
#include <vector>

#include "tests/fakes/i2c/fake_i2c_bus.hpp"
#include "tests/fakes/i2c/manual_clock.hpp"

namespace pointing::test {

// Polls a driver every step_ms for duration_ms of manual time; returns the samples it produced.
template <typename Driver>
auto run_for(Driver& drv, fakes::i2c::ManualClock& clk, double duration_ms, double step_ms = 1.0) {
  using Sample = typename decltype(drv.poll())::value_type;
  std::vector<Sample> out;
  const auto end_ns = clk.now() + static_cast<std::int64_t>(duration_ms * 1e6);
  while (clk.now() < end_ns) {
    if (auto s = drv.poll()) out.push_back(*s);
    clk.advance_ms(step_ms);
  }
  return out;
}

}  // namespace pointing::test
