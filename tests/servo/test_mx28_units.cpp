// MX-28 unit conversions and the continuous-angle unwrapper (SRV-13, SRV-14).
#include <gtest/gtest.h>

#include "drivers/servo/dynamixel/mx28_registers.hpp"
#include "drivers/servo/dynamixel/mx28_units.hpp"

namespace mx = pointing::drivers::dynamixel::mx28;

TEST(Mx28Units, P1WheelSpeedDirectionBit) {
  auto e = mx::encode_p1_wheel_speed(11.4);  // 100 units CCW
  EXPECT_EQ(e.value, 100U);
  EXPECT_FALSE(e.clamped);
  e = mx::encode_p1_wheel_speed(-11.4);  // CW: bit 10 set
  EXPECT_EQ(e.value, 100U | 0x400U);
  e = mx::encode_p1_wheel_speed(500.0);
  EXPECT_EQ(e.value, 1023U);
  EXPECT_TRUE(e.clamped);
  e = mx::encode_p1_wheel_speed(-0.01);  // rounds to 0: plain 0, not 1024 (both stop)
  EXPECT_EQ(e.value, 0U);
  EXPECT_EQ(mx::decode_p1_signed_magnitude(100 | 0x400), -100);
  EXPECT_EQ(mx::decode_p1_signed_magnitude(1023), 1023);
}

TEST(Mx28Units, P1SpeedLimitNeverZero) {
  // Moving Speed 0 in joint mode means "no speed control" (maximum): never send it as a limit.
  EXPECT_EQ(mx::encode_p1_speed_limit(0.001).value, 1U);
  EXPECT_EQ(mx::encode_p1_speed_limit(11.4).value, 100U);
}

TEST(Mx28Units, P2VelocityTwoComplementAndClamp) {
  auto e = mx::encode_p2_velocity(-22.9, 380);
  EXPECT_EQ(static_cast<std::int32_t>(e.value), -100);
  e = mx::encode_p2_velocity(1000.0, 380);
  EXPECT_EQ(static_cast<std::int32_t>(e.value), 380);
  EXPECT_TRUE(e.clamped);
}

TEST(Mx28Units, Unwrap12BitAcrossZeroBothWays) {
  mx::PositionUnwrapper u(12);
  EXPECT_EQ(u.update(4090), 4090);
  EXPECT_EQ(u.update(5), 4096 + 5);  // forward through 4095 -> 0
  EXPECT_EQ(u.update(4000), 4000);   // back again
  EXPECT_EQ(u.update(10), 4106);
  EXPECT_EQ(u.update(4095), 4095);
  EXPECT_EQ(u.update(3000), 3000);
  EXPECT_EQ(u.update(0), 4096);  // delta 1096 forward
  // Many turns backwards in 1000-count steps.
  std::int64_t expect = 4096;
  std::uint32_t raw = 0;
  for (int i = 0; i < 20; ++i) {
    raw = (raw + 4096 - 1000) % 4096;
    expect -= 1000;
    EXPECT_EQ(u.update(raw), expect);
  }
  EXPECT_EQ(u.to_raw_frame(u.continuous()), raw);
}

TEST(Mx28Units, Unwrap16And32Bit) {
  mx::PositionUnwrapper u16(16);
  EXPECT_EQ(u16.update(static_cast<std::uint16_t>(-100)), -100);
  EXPECT_EQ(u16.update(200), 200);
  mx::PositionUnwrapper u32(32);
  EXPECT_EQ(u32.update(static_cast<std::uint32_t>(-5000)), -5000);
  EXPECT_EQ(u32.update(3000), 3000);
  EXPECT_EQ(u32.update(0x7FFFFFF0), 0x7FFFFFF0);
  EXPECT_EQ(u32.update(0x80000010), 0x80000010LL);  // through INT32_MAX: continuous keeps growing
}
