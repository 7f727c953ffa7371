#pragma once
// Register-level fake of the MPU-9150 (MPU-6050 register map RM-MPU-6000A-00 rev 4.2;
// HARDWARE.md §2) with its AK8975 behind the I2C bypass. Behaves register by register:
// power-on values (all 0 except PWR_MGMT_1 = 0x40 SLEEP, WHO_AM_I = 0x68), auto-increment burst
// reads, DEVICE_RESET self-clearing and restoring defaults, SLEEP stopping sampling, data
// registers latched once per sample period = (1 + SMPLRT_DIV) / (8 kHz if DLPF_CFG ∈ {0,7} else
// 1 kHz), INT_STATUS.DATA_RDY set per latched sample when enabled and cleared by reading INT_STATUS
// (or any read with INT_RD_CLEAR), full-scale registers changing the scaling, quantisation to
// int16 and clipping at range. The AK8975 answers at 0x0C only while INT_PIN_CFG.I2C_BYPASS_EN is
// set and USER_CTRL.I2C_MST_EN is clear. Not modelled: FIFO, DMP, aux I2C master, self-test
// response, DLPF filtering dynamics beyond averaging: each latched sample is the mean of the
// inputs set since the previous one (the chip samples at 1/8 kHz internally and its DLPF keeps the
// output from aliasing), the DLPF's group delay is not modelled; the bench's sensor model owns noise.
#include <array>
#include <cstdint>
#include <functional>
#include <mutex>

#include "drivers/common/samples.hpp"
#include "tests/fakes/i2c/fake_ak8975.hpp"
#include "tests/fakes/i2c/fake_i2c_device.hpp"

namespace pointing::fakes::i2c {

// Called once per latched sample, before quantisation; may add noise, bias, or replace values
// (so it can also sample the world model at t_sample_ns). Runs under the fake's lock: it must not
// call back into the fake.
using ImuNoiseHook =
    std::function<void(std::int64_t t_sample_ns, Vec3d& accel_mps2, Vec3d& gyro_rps, double& temp_c)>;

class FakeMpu9150 final : public FakeI2cDevice {
 public:
  explicit FakeMpu9150(FakeClockFn clock, std::uint8_t address = 0x68);

  bool transfer(std::uint8_t addr7, std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override;

  // Physical input, chip axes, SI. Specific force: (0, 0, -9.80665) lying flat, z down.
  void set_specific_force_mps2(const Vec3d& f);
  void set_rate_rps(const Vec3d& w);
  void set_temp_c(double t);
  void set_noise_hook(ImuNoiseHook hook);
  void set_unresponsive(bool on);  // NACK every address, including the AK8975 behind it
  void brown_out();                // MPU registers to power-on values (bypass closes); AK keeps state
  void power_cycle();              // MPU and AK8975 to power-on values

  std::uint8_t peek(std::uint8_t r) const;    // register contents, no read side effects
  void poke(std::uint8_t r, std::uint8_t v);  // test hook: overwrite a register
  std::uint64_t samples_latched() const;
  FakeAk8975& ak8975() { return ak_; }

 private:
  void reset_locked();
  void update_locked(std::int64_t now);
  void latch_locked(std::int64_t t_sample_ns);
  void write_locked(std::uint8_t r, std::uint8_t v, std::int64_t now);
  std::int64_t period_ns_locked() const;
  bool awake_locked() const;
  bool bypass_open_locked() const;

  FakeClockFn clock_;
  std::uint8_t address_;
  mutable std::mutex m_;
  std::array<std::uint8_t, 128> regs_{};
  std::uint8_t ptr_ = 0;
  bool unresponsive_ = false;
  std::int64_t origin_ns_ = 0;
  std::int64_t last_index_ = 0;
  std::uint64_t samples_ = 0;
  Vec3d force_mps2_{0.0, 0.0, -9.80665};
  Vec3d rate_rps_{};
  Vec3d force_sum_{};  // inputs since the last latched sample, for its mean
  Vec3d rate_sum_{};
  int force_count_ = 0;
  int rate_count_ = 0;
  double temp_c_ = 25.0;
  ImuNoiseHook noise_;
  FakeAk8975 ak_;
};

}  // namespace pointing::fakes::i2c
