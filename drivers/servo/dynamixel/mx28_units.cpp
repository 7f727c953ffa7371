#include "drivers/servo/dynamixel/mx28_units.hpp"

#include <cmath>
#include <cstdlib>

#include "drivers/servo/dynamixel/mx28_registers.hpp"

namespace pointing::drivers::dynamixel::mx28 {

std::int64_t PositionUnwrapper::signed_raw(std::uint32_t raw) const noexcept {
  if (bits_ == 12) {
    return raw & 0xFFFU;  // 1.0 joint/wheel: 0..4095, wraps at 4096
  }
  if (bits_ == 16) {
    return static_cast<std::int16_t>(raw & 0xFFFFU);
  }
  return static_cast<std::int32_t>(raw);
}

std::int64_t PositionUnwrapper::update(std::uint32_t raw) noexcept {
  const std::int64_t s = signed_raw(raw);
  if (!initialised_) {
    initialised_ = true;
    last_signed_ = s;
    continuous_ = s;
    return continuous_;
  }
  const std::int64_t modulus = std::int64_t{1} << bits_;
  std::int64_t delta = (s - last_signed_) % modulus;
  if (delta >= modulus / 2) {
    delta -= modulus;
  } else if (delta < -modulus / 2) {
    delta += modulus;
  }
  continuous_ += delta;
  last_signed_ = s;
  return continuous_;
}

int decode_p1_signed_magnitude(std::uint16_t reg) noexcept {
  const int magnitude = reg & 0x3FF;
  return (reg & p1::kDirectionBit) != 0 ? -magnitude : magnitude;
}

Encoded encode_p1_wheel_speed(double horn_rpm) noexcept {
  const double units = std::round(std::fabs(horn_rpm) / p1::kSpeedRpmPerUnit);
  const bool clamped = units > p1::kSpeedMagnitudeMax || !std::isfinite(units);
  const auto magnitude = clamped ? p1::kSpeedMagnitudeMax : static_cast<std::uint32_t>(units);
  const std::uint32_t dir = horn_rpm < 0.0 && magnitude != 0 ? p1::kDirectionBit : 0U;
  return {magnitude | dir, clamped};
}

Encoded encode_p1_speed_limit(double horn_rpm) noexcept {
  const double units = std::round(std::fabs(horn_rpm) / p1::kSpeedRpmPerUnit);
  const bool clamped = units > p1::kSpeedMagnitudeMax || !std::isfinite(units);
  auto magnitude = clamped ? p1::kSpeedMagnitudeMax : static_cast<std::uint32_t>(units);
  if (magnitude == 0) {
    magnitude = 1;
  }
  return {magnitude, clamped};
}

Encoded encode_p2_velocity(double horn_rpm, std::int32_t velocity_limit) noexcept {
  double units = std::round(horn_rpm / p2::kVelocityRpmPerUnit);
  bool clamped = false;
  if (!std::isfinite(units)) {
    units = 0.0;
    clamped = true;
  } else if (std::fabs(units) > velocity_limit) {
    units = units < 0 ? -velocity_limit : velocity_limit;
    clamped = true;
  }
  return {static_cast<std::uint32_t>(static_cast<std::int32_t>(units)), clamped};
}

}  // namespace pointing::drivers::dynamixel::mx28
