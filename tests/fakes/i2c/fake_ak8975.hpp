#pragma once
// Register-level fake of the AK8975 (AKM MS1187-E-02; HARDWARE.md §3): WIA 0x48, single-
// measurement mode taking `measurement_time_ns` then returning to power-down with ST1.DRDY set,
// DRDY cleared by reading a data register or ST2, ST2.DERR when a data read starts during a
// measurement (cleared by reading ST2), ST2.HOFL when |X|+|Y|+|Z| > 2400 µT (cleared when the
// next measurement starts), fuse ROM ASA readable only in fuse-ROM mode, little-endian 13-bit
// data clipped to -4096..4095, the chip's auto-increment wrap rules, writes only to 0x0A..0x0F.
// Physical input: the field in µT in chip axes; the chip's raw output is H / (0.3 × ASA factor),
// so a driver applying the datasheet's adjustment recovers H.
// Not modelled: self-test field generator (CNTL = 0x08 measures the ambient field like 0x01; the
// datasheet's self-test windows are unconfirmed), I2CDIS.
#include <array>
#include <cstdint>
#include <functional>
#include <mutex>

#include "drivers/common/samples.hpp"
#include "tests/fakes/i2c/fake_i2c_device.hpp"

namespace pointing::fakes::i2c {

// Per measurement (HMC5883L: per averaged internal sample), before quantisation; runs under the
// fake's lock, so it must not call back into the fake.
using MagNoiseHook = std::function<void(std::int64_t t_sample_ns, Vec3d& field_ut)>;

class FakeAk8975 final : public FakeI2cDevice {
 public:
  // 7.3 ms: a commonly quoted typical measurement time (unconfirmed, HARDWARE.md §9); the driver
  // waits 10 ms. Tests change it to exercise DRDY polling.
  static constexpr std::int64_t kDefaultMeasurementNs = 7'300'000;

  explicit FakeAk8975(FakeClockFn clock, std::array<std::uint8_t, 3> asa = {168, 173, 188},
                      std::uint8_t address = 0x0C);

  bool transfer(std::uint8_t addr7, std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override;

  void set_field_ut(const Vec3d& field_ut);
  void set_noise_hook(MagNoiseHook hook);
  void set_measurement_time_ns(std::int64_t t_ns);
  void set_unresponsive(bool on);
  void power_cycle();  // registers to power-on state (power-down mode)

  std::uint8_t peek(std::uint8_t r) const;  // register contents, no read side effects
  std::uint64_t measurements() const;

 private:
  void reset_locked();
  void update_locked(std::int64_t now);
  std::uint8_t read_one_locked(std::uint8_t r);
  static std::uint8_t next_ptr(std::uint8_t p);

  FakeClockFn clock_;
  std::uint8_t address_;
  std::array<std::uint8_t, 3> asa_;
  mutable std::mutex m_;
  std::array<std::uint8_t, 0x13> regs_{};
  std::uint8_t ptr_ = 0;
  bool measuring_ = false;
  std::int64_t measure_end_ns_ = 0;
  std::int64_t measurement_ns_ = kDefaultMeasurementNs;
  bool unresponsive_ = false;
  Vec3d field_ut_{};
  MagNoiseHook noise_;
  std::uint64_t measurements_ = 0;
};

}  // namespace pointing::fakes::i2c
