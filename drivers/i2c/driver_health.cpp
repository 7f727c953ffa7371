#include "drivers/i2c/driver_health.hpp"

namespace pointing::drivers::i2c {

const char* to_string(DriverState s) noexcept {
  switch (s) {
    case DriverState::probe:
      return "probe";
    case DriverState::reset:
      return "reset";
    case DriverState::configure:
      return "configure";
    case DriverState::self_test:
      return "self_test";
    case DriverState::running:
      return "running";
    case DriverState::lost:
      return "lost";
  }
  return "unknown";
}

}  // namespace pointing::drivers::i2c
