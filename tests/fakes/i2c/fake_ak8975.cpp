#include "tests/fakes/i2c/fake_ak8975.hpp"

#include <algorithm>
#include <cmath>

#include "drivers/i2c/ak8975/registers.hpp"

namespace pointing::fakes::i2c {

using namespace drivers::i2c::ak8975;

FakeAk8975::FakeAk8975(FakeClockFn clock, std::array<std::uint8_t, 3> asa, std::uint8_t address)
    : clock_(std::move(clock)), address_(address), asa_(asa) {
  reset_locked();
}

void FakeAk8975::reset_locked() {
  regs_.fill(0);
  regs_[reg(Register::WIA)] = kWiaValue;
  ptr_ = 0;
  measuring_ = false;
}

void FakeAk8975::power_cycle() {
  std::lock_guard lk(m_);
  reset_locked();
}
void FakeAk8975::set_field_ut(const Vec3d& f) {
  std::lock_guard lk(m_);
  field_ut_ = f;
}
void FakeAk8975::set_noise_hook(MagNoiseHook hook) {
  std::lock_guard lk(m_);
  noise_ = std::move(hook);
}
void FakeAk8975::set_measurement_time_ns(std::int64_t t) {
  std::lock_guard lk(m_);
  measurement_ns_ = t;
}
void FakeAk8975::set_unresponsive(bool on) {
  std::lock_guard lk(m_);
  unresponsive_ = on;
}
std::uint8_t FakeAk8975::peek(std::uint8_t r) const {
  std::lock_guard lk(m_);
  return r < regs_.size() ? regs_[r] : 0;
}
std::uint64_t FakeAk8975::measurements() const {
  std::lock_guard lk(m_);
  return measurements_;
}

void FakeAk8975::update_locked(std::int64_t now) {
  if (!measuring_ || now < measure_end_ns_) return;
  measuring_ = false;
  ++measurements_;
  Vec3d h = field_ut_;
  if (noise_) noise_(measure_end_ns_, h);
  double sum_abs_ut = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    sum_abs_ut += std::fabs(h[i]);
    // Raw output before the fuse-ROM adjustment (datasheet §8.3.11), quantised and clipped.
    const double factor = (asa_[i] - 128.0) * 0.5 / 128.0 + 1.0;
    const long raw = std::clamp(std::lround(h[i] / (kUtPerLsb * factor)), static_cast<long>(kRawMin),
                                static_cast<long>(kRawMax));
    const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(raw));
    regs_[reg(Register::HXL) + 2 * i] = static_cast<std::uint8_t>(u & 0xFF);
    regs_[reg(Register::HXL) + 2 * i + 1] = static_cast<std::uint8_t>(u >> 8);
  }
  if (sum_abs_ut > kOverflowSumUt) regs_[reg(Register::ST2)] |= ST2_HOFL;
  regs_[reg(Register::ST1)] |= ST1_DRDY;
  regs_[reg(Register::CNTL)] = CNTL_POWER_DOWN;  // single mode ends in power-down (§6.3)
}

std::uint8_t FakeAk8975::next_ptr(std::uint8_t p) {
  if (p == 0x0C) return 0x00;  // 0x00..0x0C wrap (datasheet §7.2.3)
  if (p == 0x12) return 0x10;  // fuse ROM wraps within 0x10..0x12
  return static_cast<std::uint8_t>(p + 1);
}

std::uint8_t FakeAk8975::read_one_locked(std::uint8_t r) {
  if (r >= regs_.size()) return 0;
  if (r >= reg(Register::ASAX)) {
    // Valid only in fuse-ROM access mode; otherwise the datasheet says the data is incorrect.
    return regs_[reg(Register::CNTL)] == CNTL_FUSE_ROM ? asa_[r - reg(Register::ASAX)] : 0x00;
  }
  const std::uint8_t v = regs_[r];
  if (r >= reg(Register::HXL) && r <= reg(Register::ST2)) regs_[reg(Register::ST1)] &= ~ST1_DRDY;
  if (r == reg(Register::ST2)) regs_[r] &= ~ST2_DERR;
  return v;
}

bool FakeAk8975::transfer(std::uint8_t addr7, std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) {
  std::lock_guard lk(m_);
  if (addr7 != address_ || unresponsive_) return false;
  const std::int64_t now = clock_();
  update_locked(now);
  if (!tx.empty()) {
    ptr_ = tx[0];
    for (std::size_t i = 1; i < tx.size(); ++i) {
      const std::uint8_t r = ptr_;
      if (r >= reg(Register::CNTL) && r <= reg(Register::I2CDIS)) {  // only these are writable
        regs_[r] = tx[i];
        if (r == reg(Register::CNTL)) {
          const std::uint8_t mode = tx[i] & 0x0F;
          if (mode == CNTL_SINGLE || mode == CNTL_SELF_TEST) {
            measuring_ = true;
            measure_end_ns_ = now + measurement_ns_;
            regs_[reg(Register::ST2)] &= ~ST2_HOFL;  // HOFL clears when the next measurement starts
          }
        }
      }
      ptr_ = next_ptr(ptr_);
    }
  }
  if (!rx.empty()) {
    // DERR: a data read that starts outside the data-readable window (during a measurement).
    if (measuring_ && ptr_ >= reg(Register::HXL) && ptr_ <= reg(Register::HZH)) {
      regs_[reg(Register::ST2)] |= ST2_DERR;
    }
    for (auto& b : rx) {
      b = read_one_locked(ptr_);
      ptr_ = next_ptr(ptr_);
    }
  }
  return true;
}

}  // namespace pointing::fakes::i2c
