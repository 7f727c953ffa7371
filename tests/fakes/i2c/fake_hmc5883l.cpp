#include "tests/fakes/i2c/fake_hmc5883l.hpp"

#include <cmath>

#include "drivers/i2c/hmc5883l/registers.hpp"

namespace pointing::fakes::i2c {

using namespace drivers::i2c::hmc5883l;

FakeHmc5883l::FakeHmc5883l(FakeClockFn clock, std::uint8_t address)
    : clock_(std::move(clock)), address_(address) {
  reset_locked();
}

void FakeHmc5883l::reset_locked() {
  regs_.fill(0);
  regs_[reg(Register::CONFIG_A)] = kConfigADefault;
  regs_[reg(Register::CONFIG_B)] = kConfigBDefault;
  regs_[reg(Register::MODE)] = MODE_SINGLE;  // power-on default (Table 12)
  regs_[reg(Register::ID_A)] = kIdA;
  regs_[reg(Register::ID_A) + 1] = kIdB;
  regs_[reg(Register::ID_C)] = kIdC;
  active_gain_code_ = kConfigBDefault >> CRB_GN_SHIFT;
  ptr_ = 0;
  single_pending_ = false;
  last_index_ = 0;
}

void FakeHmc5883l::brown_out() {
  std::lock_guard lk(m_);
  reset_locked();
}
void FakeHmc5883l::set_field_ut(const Vec3d& f) {
  std::lock_guard lk(m_);
  field_ut_ = f;
}
void FakeHmc5883l::set_axis_sensitivity(const Vec3d& s) {
  std::lock_guard lk(m_);
  sensitivity_ = s;
}
void FakeHmc5883l::set_noise_hook(MagNoiseHook hook) {
  std::lock_guard lk(m_);
  noise_ = std::move(hook);
}
void FakeHmc5883l::set_unresponsive(bool on) {
  std::lock_guard lk(m_);
  unresponsive_ = on;
}
std::uint8_t FakeHmc5883l::peek(std::uint8_t r) const {
  std::lock_guard lk(m_);
  return r < regs_.size() ? regs_[r] : 0;
}
std::uint64_t FakeHmc5883l::measurements() const {
  std::lock_guard lk(m_);
  return measurements_;
}

void FakeHmc5883l::latch_locked(std::int64_t t_ns) {
  ++measurements_;
  const std::uint8_t cra = regs_[reg(Register::CONFIG_A)];
  const int n_avg = 1 << ((cra >> CRA_MA_SHIFT) & 0x03);
  const std::uint8_t ms = cra & CRA_MS_MASK;
  const double gain = kGainLsbPerGauss[active_gain_code_];
  std::array<double, 3> counts{};
  for (int k = 0; k < n_avg; ++k) {
    Vec3d h = field_ut_;
    if (noise_) noise_(t_ns, h);
    for (std::size_t i = 0; i < 3; ++i) {
      double gauss = h[i] / kUtPerGauss;
      if (ms == CRA_MS_POS_BIAS) gauss = kSelfTestFieldGauss[i];
      if (ms == CRA_MS_NEG_BIAS) gauss = -kSelfTestFieldGauss[i];
      counts[i] += gauss * gain * sensitivity_[i] / n_avg;
    }
  }
  // Register order X, Z, Y (Table 1); out-of-range axes read -4096 (p.15).
  const std::size_t axis_at[3] = {0, 2, 1};
  for (std::size_t slot = 0; slot < 3; ++slot) {
    long raw = std::lround(counts[axis_at[slot]]);
    if (raw < kRawMin || raw > kRawMax) raw = kOverflowValue;
    const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(raw));
    regs_[reg(Register::DATA_X_MSB) + 2 * slot] = static_cast<std::uint8_t>(u >> 8);
    regs_[reg(Register::DATA_X_MSB) + 2 * slot + 1] = static_cast<std::uint8_t>(u & 0xFF);
  }
  regs_[reg(Register::STATUS)] |= STATUS_RDY;
  // The gain written to Config B applies from the measurement after the next one (p.13).
  active_gain_code_ = regs_[reg(Register::CONFIG_B)] >> CRB_GN_SHIFT;
}

void FakeHmc5883l::update_locked(std::int64_t now) {
  const std::uint8_t md = regs_[reg(Register::MODE)] & MODE_MASK;
  if (md == MODE_CONTINUOUS) {
    const std::uint8_t dout = (regs_[reg(Register::CONFIG_A)] >> CRA_DO_SHIFT) & 0x07;
    const double rate_hz = dout < 7 ? kRateHz[dout] : kRateHz[6];
    const auto period = static_cast<std::int64_t>(1e9 / rate_hz);
    // First result after 2/f_DO, then every 1/f_DO (HARDWARE.md §4.4).
    const std::int64_t n = (now - origin_ns_) / period;
    if (n >= 2 && n > last_index_) {
      last_index_ = n;
      latch_locked(origin_ns_ + n * period);
    }
  } else if (single_pending_ && now >= single_done_ns_) {
    single_pending_ = false;
    latch_locked(single_done_ns_);
  }
}

std::uint8_t FakeHmc5883l::next_ptr(std::uint8_t p) {
  if (p == reg(Register::DATA_Y_LSB)) return reg(Register::DATA_X_MSB);  // re-point after the 6 data bytes
  if (p >= reg(Register::ID_C)) return 0;                                // wraps at 12 to 0
  return static_cast<std::uint8_t>(p + 1);
}

bool FakeHmc5883l::transfer(std::uint8_t addr7, std::span<const std::uint8_t> tx,
                            std::span<std::uint8_t> rx) {
  std::lock_guard lk(m_);
  if (addr7 != address_ || unresponsive_) return false;
  const std::int64_t now = clock_();
  update_locked(now);
  if (!tx.empty()) {
    ptr_ = tx[0];
    for (std::size_t i = 1; i < tx.size(); ++i) {
      const std::uint8_t r = ptr_;
      if (r <= reg(Register::MODE)) {
        regs_[r] = tx[i];
        // A mode or configuration change restarts the measurement timing.
        origin_ns_ = now;
        last_index_ = 0;
        if (r == reg(Register::MODE) && (tx[i] & MODE_MASK) == MODE_SINGLE) {
          single_pending_ = true;
          single_done_ns_ = now + kModeSettleNs;
        }
      }
      ptr_ = next_ptr(ptr_);
    }
  }
  for (auto& b : rx) {
    b = ptr_ < regs_.size() ? regs_[ptr_] : 0;
    ptr_ = next_ptr(ptr_);
  }
  return true;
}

}  // namespace pointing::fakes::i2c
