#include "drivers/i2c/ak8975/ak8975.hpp"

#include <cstdio>
#include <stdexcept>

namespace pointing::drivers::i2c {
namespace {

using namespace ak8975;

std::string hex2(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "0x%02X", v);
  return buf;
}

}  // namespace

Vec3d ak8975_decode_ut(std::span<const std::uint8_t, 6> d, const std::array<std::uint8_t, 3>& asa) {
  Vec3d out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto raw = static_cast<std::int16_t>(static_cast<std::uint16_t>(d[2 * i] | (d[2 * i + 1] << 8)));
    out[i] = raw * ak8975_asa_factor(asa[i]) * kUtPerLsb;
  }
  return out;
}

Ak8975::Ak8975(I2cBus& bus, const Ak8975Config& cfg, ClockFn clock)
    : bus_(bus), cfg_(cfg), clock_(std::move(clock)), backoff_(cfg.backoff_first_ns, cfg.backoff_max_ns) {
  if (!(cfg.rate_hz > 0.0) || cfg.rate_hz > 1e9 / static_cast<double>(cfg.measurement_wait_ns)) {
    throw std::invalid_argument("ak8975: rate_hz must be > 0 and leave room for the measurement wait");
  }
  period_ns_ = static_cast<std::int64_t>(1e9 / cfg.rate_hz);
}

std::string Ak8975::describe() const { return "AK8975 on " + bus_.name() + " at " + hex2(cfg_.address); }

Result<void, std::string> Ak8975::start() {
  std::uint8_t wia = 0;
  const auto st = read_regs(bus_, cfg_.address, reg(Register::WIA), {&wia, 1});
  const std::int64_t now = clock_();
  if (!st) {
    count_failure(counters_, st.error());
    go_lost(now);
    return Unexpected{"AK8975 not found on " + bus_.name() + " at " + hex2(cfg_.address) + ": " +
                      to_string(st.error().error) + " (is the MPU-9150 bypass enabled?)"};
  }
  if (wia != kWiaValue) {
    ++counters_.bad_register;
    go_lost(now);
    return Unexpected{describe() + ": WIA reads " + hex2(wia) + ", expected " + hex2(kWiaValue)};
  }
  if (!probe_and_read_fuse(now)) return Unexpected{describe() + ": fuse-ROM read failed"};
  return {};
}

bool Ak8975::probe_and_read_fuse(std::int64_t now) {
  std::uint8_t wia = 0;
  I2cStatus st = read_regs(bus_, cfg_.address, reg(Register::WIA), {&wia, 1});
  if (st && wia != kWiaValue) {
    ++counters_.bad_register;
    go_lost(now);
    return false;
  }
  if (st) {
    state_ = DriverState::configure;
    // ASA is valid only in fuse-ROM access mode (datasheet §8.3.11); return to power-down after.
    st = write_reg(bus_, cfg_.address, reg(Register::CNTL), CNTL_FUSE_ROM);
  }
  if (st) st = read_regs(bus_, cfg_.address, reg(Register::ASAX), asa_);
  if (st) st = write_reg(bus_, cfg_.address, reg(Register::CNTL), CNTL_POWER_DOWN);
  if (!st) {
    fail(st.error(), now, false);
    return false;
  }
  state_ = DriverState::running;
  measuring_ = false;
  consecutive_failures_ = 0;
  backoff_.reset();
  next_trigger_ns_ = now;
  next_action_ns_ = 0;
  return true;
}

std::optional<MagSample> Ak8975::poll() {
  const std::int64_t now = clock_();
  if (now < next_action_ns_) return std::nullopt;
  switch (state_) {
    case DriverState::running:
      return step_running(now);
    case DriverState::lost:
      // A failed probe has already scheduled the next attempt (go_lost, back-off).
      if (probe_and_read_fuse(now)) ++counters_.reconfigures;
      return std::nullopt;
    default:
      probe_and_read_fuse(now);
      return std::nullopt;
  }
}

void Ak8975::go_lost(std::int64_t now) {
  if (state_ != DriverState::lost) ++counters_.lost;
  state_ = DriverState::lost;
  measuring_ = false;
  next_action_ns_ = now + backoff_.next_delay_ns();
}

void Ak8975::fail(const I2cFault& f, std::int64_t now, bool in_running) {
  count_failure(counters_, f);
  ++consecutive_failures_;
  if (!in_running || consecutive_failures_ >= cfg_.lost_after_failures) go_lost(now);
}

std::optional<MagSample> Ak8975::step_running(std::int64_t now) {
  if (!measuring_) {
    if (now < next_trigger_ns_) {
      next_action_ns_ = next_trigger_ns_;
      return std::nullopt;
    }
    const auto st = write_reg(bus_, cfg_.address, reg(Register::CNTL), CNTL_SINGLE);
    if (!st) {
      fail(st.error(), now, true);
      return std::nullopt;
    }
    consecutive_failures_ = 0;
    measuring_ = true;
    trigger_ns_ = now;
    // Keep the trigger grid; if we fell behind, restart it from now rather than bursting.
    next_trigger_ns_ =
        (next_trigger_ns_ + period_ns_ > now) ? next_trigger_ns_ + period_ns_ : now + period_ns_;
    next_action_ns_ = now + cfg_.measurement_wait_ns;
    return std::nullopt;
  }

  std::uint8_t st1 = 0;
  auto st = read_regs(bus_, cfg_.address, reg(Register::ST1), {&st1, 1});
  if (!st) {
    fail(st.error(), now, true);
    return std::nullopt;
  }
  if ((st1 & ST1_DRDY) == 0) {
    ++counters_.data_not_ready;
    if (now - trigger_ns_ > cfg_.drdy_timeout_ns) {  // measurement never finished: trigger again
      ++counters_.timeout;
      measuring_ = false;
      next_action_ns_ = 0;
    } else {
      next_action_ns_ = now + 1'000'000;
    }
    return std::nullopt;
  }
  // HXL..HZH then ST2 in one burst; reading ST2 ends the read window (datasheet §6.4.1).
  std::array<std::uint8_t, 7> buf{};
  const std::int64_t t0 = clock_();
  st = read_regs(bus_, cfg_.address, reg(Register::HXL), buf);
  const std::int64_t t1 = clock_();
  measuring_ = false;
  next_action_ns_ = next_trigger_ns_;
  if (!st) {
    fail(st.error(), now, true);
    return std::nullopt;
  }
  consecutive_failures_ = 0;

  if (++reads_since_verify_ >= cfg_.reverify_every_reads) {
    reads_since_verify_ = 0;
    std::uint8_t wia = 0;
    const auto vs = read_regs(bus_, cfg_.address, reg(Register::WIA), {&wia, 1});
    if (vs && wia != kWiaValue) {
      ++counters_.bad_register;
      go_lost(now);
      return std::nullopt;
    }
  }

  const std::uint8_t st2 = buf[6];
  if ((st2 & ST2_DERR) != 0) {  // read began outside the data-readable window: data invalid
    ++counters_.data_error;
    return std::nullopt;
  }
  MagSample s;
  s.t_mono_ns = t0 + (t1 - t0) / 2;
  s.sensor = MagSensor::ak8975;
  s.field_ut = ak8975_decode_ut(std::span<const std::uint8_t, 6>(buf.data(), 6), asa_);
  if ((st2 & ST2_HOFL) != 0) {  // |X|+|Y|+|Z| > 2400 µT: flagged, values not usable
    ++counters_.overflow;
    s.overflow = true;
  }
  ++counters_.samples;
  return s;
}

}  // namespace pointing::drivers::i2c
