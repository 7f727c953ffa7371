#pragma once
// Register-level fake of the HMC5883L (Honeywell datasheet; HARDWARE.md §4): ID "H43", Config A
// (averaging, rate, bias), Config B (gain), Mode (continuous: first result after 2/f_DO, then
// every 1/f_DO; single: one result ~6 ms after the write), data X, Z, Y big-endian, -4096 when
// an axis leaves -2048..2047, the first measurement after a gain change made with the old gain,
// Status.RDY, register pointer re-pointing to 0x03 after 0x08 and wrapping after 0x0C.
// Self-test: with positive (negative) bias the output is +(−) the offset-strap field
// 1.16/1.16/1.08 Ga × gain × axis sensitivity (the chip subtracts the ambient field, §4.5).
// set_axis_sensitivity() models the per-axis gain error that self-test calibration measures.
// Averaging: the noise hook runs once per averaged internal sample, so averaging reduces noise.
// Not modelled: Status.LOCK (the driver always reads all six bytes), the DRDY pin.
#include <array>
#include <cstdint>
#include <mutex>

#include "drivers/common/samples.hpp"
#include "tests/fakes/i2c/fake_ak8975.hpp"  // MagNoiseHook
#include "tests/fakes/i2c/fake_i2c_device.hpp"

namespace pointing::fakes::i2c {

class FakeHmc5883l final : public FakeI2cDevice {
 public:
  explicit FakeHmc5883l(FakeClockFn clock, std::uint8_t address = 0x1E);

  bool transfer(std::uint8_t addr7, std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override;

  void set_field_ut(const Vec3d& field_ut);       // chip axes
  void set_axis_sensitivity(const Vec3d& scale);  // 1.0 = datasheet gain
  void set_noise_hook(MagNoiseHook hook);
  void set_unresponsive(bool on);
  void brown_out();  // registers to power-on values (single mode, default gain)
  void power_cycle() { brown_out(); }

  std::uint8_t peek(std::uint8_t r) const;  // register contents, no read side effects
  std::uint64_t measurements() const;

 private:
  void reset_locked();
  void update_locked(std::int64_t now);
  void latch_locked(std::int64_t t_ns);
  static std::uint8_t next_ptr(std::uint8_t p);

  FakeClockFn clock_;
  std::uint8_t address_;
  mutable std::mutex m_;
  std::array<std::uint8_t, 13> regs_{};
  std::uint8_t ptr_ = 0;
  bool unresponsive_ = false;
  std::uint8_t active_gain_code_ = 1;  // gain the next measurement uses
  std::int64_t origin_ns_ = 0;         // continuous mode entered / reconfigured
  std::int64_t last_index_ = 0;
  bool single_pending_ = false;
  std::int64_t single_done_ns_ = 0;
  Vec3d field_ut_{};
  Vec3d sensitivity_{1.0, 1.0, 1.0};
  MagNoiseHook noise_;
  std::uint64_t measurements_ = 0;
};

}  // namespace pointing::fakes::i2c
