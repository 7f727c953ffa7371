#pragma once
// A fake chip on a fake I2C bus: it sees each transaction as the chip would (register pointer
// byte, written bytes, bytes clocked out on the read). Implementations lock their own state, so
// the bench's world thread may set physical inputs while a server thread runs transactions.
#include <cstdint>
#include <functional>
#include <span>

namespace pointing::fakes::i2c {

using FakeClockFn = std::function<std::int64_t()>;

class FakeI2cDevice {
 public:
  virtual ~FakeI2cDevice() = default;
  // Runs one transaction if this chip acknowledges addr7 right now; returns false (no side
  // effects) when it does not, which the bus reports as a NACK.
  virtual bool transfer(std::uint8_t addr7, std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) = 0;
};

}  // namespace pointing::fakes::i2c
