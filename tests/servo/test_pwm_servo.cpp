// Sysfs PWM elevation servo against a fake sysfs tree (SRV-17 .. SRV-20).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "drivers/servo/pwm/pwm_servo.hpp"
#include "drivers/servo/pwm/sysfs_pwm.hpp"
#include "tests/fakes/servo/fake_sysfs_pwm.hpp"

namespace pwm = pointing::drivers::pwm;
using pointing::ElServoCommand;
using pointing::testing::FakeSysfsPwm;

namespace {

pwm::PwmServoConfig config(const FakeSysfsPwm& fake, unsigned channel = 0) {
  pwm::PwmServoConfig c;
  c.pwm.root = fake.root();
  c.pwm.chip = 0;
  c.pwm.channel = channel;
  c.pwm.period_ns = 20'000'000;
  c.calibration.pulse_at_0deg_us = 1000.0;
  c.calibration.pulse_at_90deg_us = 2000.0;
  return c;
}

ElServoCommand el(double deg, bool enable = true) {
  ElServoCommand c;
  c.joint_deg = deg;
  c.enable = enable;
  return c;
}

}  // namespace

// SRV-17: export, period before duty, duty in ns, enable.
TEST(PwmServo, ExportsAndWritesPeriodDutyEnable) {
  FakeSysfsPwm fake;
  auto s = pwm::PwmServo::open(config(fake));
  ASSERT_TRUE(s) << s.error();
  auto ch = fake.read(0);
  EXPECT_TRUE(ch.exported);
  EXPECT_EQ(ch.period_ns, 20'000'000);
  EXPECT_EQ(ch.duty_ns, 0);
  EXPECT_FALSE(ch.enabled);  // stays off until the first command
  EXPECT_EQ(ch.polarity, "normal");
  ASSERT_TRUE(s->command(el(45.0)));
  ch = fake.read(0);
  EXPECT_EQ(ch.duty_ns, 1'500'000);
  EXPECT_TRUE(ch.enabled);
  EXPECT_TRUE(ch.valid());
  ASSERT_TRUE(s->command(el(9.0)));
  EXPECT_EQ(fake.read(0).duty_ns, 1'100'000);  // a shorter value overwrites a longer one cleanly
}

// SRV-19: hard limits 0–85°, clamped and counted.
TEST(PwmServo, ClampsToElevationLimits) {
  FakeSysfsPwm fake;
  auto s = pwm::PwmServo::open(config(fake));
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->command(el(100.0)));
  EXPECT_EQ(fake.read(0).duty_ns, 1'944'444);  // 85°: 1000 + 85/90 × 1000 µs
  EXPECT_DOUBLE_EQ(s->last_joint_deg(), 85.0);
  ASSERT_TRUE(s->command(el(-5.0)));
  EXPECT_EQ(fake.read(0).duty_ns, 1'000'000);
  ASSERT_TRUE(s->command(el(std::nan(""))));
  EXPECT_EQ(fake.read(0).duty_ns, 1'000'000);
  EXPECT_EQ(s->counters().angle_clamped, 3U);
}

TEST(PwmServo, PulseLimitsClampACalibrationThatOvershoots) {
  FakeSysfsPwm fake;
  auto c = config(fake);
  c.calibration.pulse_at_90deg_us = 2600.0;  // would ask for 2456 µs at 85°
  auto s = pwm::PwmServo::open(c);
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->command(el(85.0)));
  EXPECT_EQ(fake.read(0).duty_ns, 2'000'000);
  EXPECT_EQ(s->counters().pulse_clamped, 1U);
}

// SRV-19: per-servo calibration table.
TEST(PwmServo, CalibrationTableIsPiecewiseLinear) {
  pwm::PwmServoCalibration cal;
  cal.table = {{0.0, 1100.0}, {30.0, 1400.0}, {90.0, 1900.0}};
  EXPECT_DOUBLE_EQ(pwm::joint_deg_to_pulse_us(cal, 15.0), 1250.0);
  EXPECT_DOUBLE_EQ(pwm::joint_deg_to_pulse_us(cal, 60.0), 1650.0);
  EXPECT_DOUBLE_EQ(pwm::joint_deg_to_pulse_us(cal, 30.0), 1400.0);
  FakeSysfsPwm fake;
  auto c = config(fake);
  c.calibration = cal;
  c.calibration.table.push_back({80.0, 2000.0});  // not increasing
  EXPECT_FALSE(pwm::PwmServo::open(c));
}

// SRV-18: already exported, and the udev race (pwmN/ appears late).
TEST(PwmServo, ToleratesAlreadyExportedChannel) {
  FakeSysfsPwm fake;
  fake.export_now(1);
  auto s = pwm::PwmServo::open(config(fake, 1));
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE(s->command(el(0.0)));
  EXPECT_EQ(fake.read(1).duty_ns, 1'000'000);
}

TEST(PwmServo, WaitsForTheChannelToAppear) {
  FakeSysfsPwm fake(0, 2, /*export_delay_ms=*/60);
  auto s = pwm::PwmServo::open(config(fake));
  ASSERT_TRUE(s) << s.error();
  EXPECT_EQ(fake.read(0).period_ns, 20'000'000);
}

TEST(PwmServo, MissingChipAndTimeoutAreClearErrors) {
  FakeSysfsPwm fake;
  auto c = config(fake);
  c.pwm.chip = 7;
  auto s = pwm::PwmServo::open(c);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("pwmchip7"), std::string::npos) << s.error();
  c = config(fake, 5);  // npwm = 2: the fake never creates pwm5
  c.pwm.export_wait_ns = 50'000'000;
  s = pwm::PwmServo::open(c);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("did not become writable"), std::string::npos) << s.error();
}

TEST(PwmServo, PulseLongerThanPeriodIsRejected) {
  FakeSysfsPwm fake;
  auto c = config(fake);
  c.pwm.period_ns = 1'500'000;
  EXPECT_FALSE(pwm::PwmServo::open(c));
}

TEST(PwmServo, DisableOnCommandAndOnShutdown) {
  FakeSysfsPwm fake;
  {
    auto s = pwm::PwmServo::open(config(fake));
    ASSERT_TRUE(s);
    ASSERT_TRUE(s->command(el(30.0)));
    EXPECT_TRUE(fake.read(0).enabled);
    ASSERT_TRUE(s->command(el(30.0, false)));
    EXPECT_FALSE(fake.read(0).enabled);
    ASSERT_TRUE(s->command(el(30.0)));
    EXPECT_TRUE(fake.read(0).enabled);
  }
  EXPECT_FALSE(fake.read(0).enabled);  // destructor disabled the output
}

TEST(SysfsPwm, RejectsDutyAbovePeriod) {
  FakeSysfsPwm fake;
  pwm::SysfsPwmConfig c;
  c.root = fake.root();
  auto p = pwm::SysfsPwm::open(c);
  ASSERT_TRUE(p);
  EXPECT_FALSE(p->set_duty_ns(30'000'000));
  EXPECT_FALSE(p->set_duty_ns(-1));
  EXPECT_TRUE(p->set_duty_ns(20'000'000));
}
