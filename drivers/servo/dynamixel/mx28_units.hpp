#pragma once
// MX-28 unit conversions and the continuous-angle unwrapper, kept pure so they are tested
// without a bus. Joint = gimbal azimuth axis; horn = servo output shaft. The paper's external
// gear is 1:2 (joint = horn / 2); `gear_ratio` = horn revolutions per joint revolution.
#include <cstdint>

namespace pointing::drivers::dynamixel::mx28 {

// Extends a wrapping raw position (12-bit 0..4095 on 1.0 joint/wheel mode, 16-bit two's
// complement in 1.0 multi-turn mode, 32-bit on 2.0) into a continuous count. Correct as long as
// the horn turns less than half the modulus between two reads (at the MX-28's 55 rpm no-load
// speed, half a turn takes 0.55 s; the daemon reads at ≥ 100 Hz).
class PositionUnwrapper {
 public:
  explicit PositionUnwrapper(int raw_bits) : bits_(raw_bits) {}
  // `raw` as read from the register (unsigned bits); returns the continuous horn count.
  std::int64_t update(std::uint32_t raw) noexcept;
  bool initialised() const noexcept { return initialised_; }
  std::int64_t continuous() const noexcept { return continuous_; }
  // Raw goal value that lands on `continuous_count` given the current wrap offset.
  std::int64_t to_raw_frame(std::int64_t continuous_count) const noexcept {
    return continuous_count - (continuous_ - last_signed_);
  }
  void reset() noexcept { initialised_ = false; }

 private:
  std::int64_t signed_raw(std::uint32_t raw) const noexcept;
  int bits_;
  bool initialised_ = false;
  std::int64_t last_signed_ = 0;
  std::int64_t continuous_ = 0;
};

// Protocol 1.0 speed/load registers: bits 9:0 magnitude, bit 10 = CW (HARDWARE.md §6.2).
// Returns a signed magnitude, CCW positive.
int decode_p1_signed_magnitude(std::uint16_t reg) noexcept;

struct Encoded {
  std::uint32_t value;  // register bits
  bool clamped;         // request exceeded the register's range
};
// Wheel-mode Moving Speed from a signed horn speed (CCW positive), 0.114 rpm/unit, 1023 max.
Encoded encode_p1_wheel_speed(double horn_rpm) noexcept;
// Joint/multi-turn Moving Speed (a limit, magnitude only). 0 on the MX-28 means "maximum", so a
// request that rounds to 0 is sent as 1 (0.114 rpm) instead.
Encoded encode_p1_speed_limit(double horn_rpm) noexcept;
// 2.0 Goal Velocity, 0.229 rpm/unit, two's complement, clamped to ±velocity_limit.
Encoded encode_p2_velocity(double horn_rpm, std::int32_t velocity_limit) noexcept;

inline constexpr double kTwoPi = 6.283185307179586;
inline constexpr double rps_to_rpm(double rps) noexcept { return rps * 60.0 / kTwoPi; }
inline constexpr double rpm_to_rps(double rpm) noexcept { return rpm * kTwoPi / 60.0; }

}  // namespace pointing::drivers::dynamixel::mx28
