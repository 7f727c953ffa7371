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

TableResult write_and_verify_table(I2cBus& bus, std::uint8_t addr7, std::span<const RegisterSetting> table) {
  for (const RegisterSetting& r : table) {
    const auto st = write_reg(bus, addr7, r.reg, r.value_to_write());
    if (!st) return {TableOutcome::bus_fault, st.error()};
  }
  for (const RegisterSetting& r : table) {
    std::uint8_t v = 0;
    const auto st = read_regs(bus, addr7, r.reg, {&v, 1});
    if (!st) return {TableOutcome::bus_fault, st.error()};
    if (!r.matches(v)) return {TableOutcome::mismatch, {}};
  }
  return {};
}

}  // namespace pointing::drivers::i2c
