// EST-26: a calibration scaled to the site's field strength turns the MEKF's |B| gate on, so a servo
// current or a nearby magnet that changes the field's strength is refused instead of steering the
// heading. The daemon's calibrations are scaled to the WMM F (daemon/estimate/mag_calibration.hpp);
// before EST-26 the daemon never set the gate's expected field, so it was off in flight.
#include <gtest/gtest.h>

#include "daemon/estimate/mekf.hpp"

namespace pointing::estimate_test {
namespace {

// A level, still payload facing north (elevation frame = NED): the field in chip axes is the NED field.
constexpr double kNorthUt = 38.0;
constexpr double kDownUt = 10.0;  // |B| = 39.3 µT, dip 14.7° (the bench site's field, roughly)

ImuSample still_level(std::int64_t t_ns) {
  ImuSample s;
  s.t_mono_ns = t_ns;
  s.accel_mps2 = {0.0, 0.0, -9.80665};  // FRD: at rest the specific force points up
  s.temp_c = 25.0;
  return s;
}

MagSample field_times(double factor, std::int64_t t_ns) {
  MagSample m;
  m.t_mono_ns = t_ns;
  m.field_ut = {factor * kNorthUt, 0.0, factor * kDownUt};
  return m;
}

// Settles the filter for 2 s on the true field, then shows it one sample `factor` times as strong.
estimate::MagUpdate after_settling(const estimate::MagCalibration& calibration, double factor) {
  estimate::MekfConfig config;
  config.mag_calibration = calibration;
  estimate::Mekf f(config);
  std::int64_t t_ns = 0;
  for (int i = 0; i < 400; ++i) {
    t_ns += 5'000'000;
    f.update_imu(still_level(t_ns));
    if (i % 3 == 0) f.update_mag(field_times(1.0, t_ns), 0.0);
  }
  return f.update_mag(field_times(factor, t_ns + 1'000'000), 0.0);
}

estimate::MagCalibration identity_calibration(double field_ut) {
  estimate::MagCalibration c;
  c.field_ut = field_ut;
  c.valid = true;
  return c;
}

TEST(MekfFieldGate, ACalibrationScaledToTheFieldRefusesAFieldOfTheWrongStrength) {
  const double field_ut = std::hypot(kNorthUt, kDownUt);
  EXPECT_EQ(after_settling(identity_calibration(field_ut), 1.30), estimate::MagUpdate::field_rejected);
  EXPECT_EQ(after_settling(identity_calibration(field_ut), 0.80), estimate::MagUpdate::field_rejected);
  EXPECT_EQ(after_settling(identity_calibration(field_ut), 1.05), estimate::MagUpdate::ok);
}

TEST(MekfFieldGate, ACalibrationSetLaterMovesTheGateToItsField) {
  const double field_ut = std::hypot(kNorthUt, kDownUt);
  estimate::Mekf f;  // no calibration: no gate
  f.set_mag_calibration(identity_calibration(1.3 * field_ut));
  std::int64_t t_ns = 0;
  estimate::MagUpdate last = estimate::MagUpdate::ok;
  for (int i = 0; i < 400; ++i) {
    t_ns += 5'000'000;
    f.update_imu(still_level(t_ns));
    if (i % 3 == 0) last = f.update_mag(field_times(1.0, t_ns), 0.0);
  }
  EXPECT_EQ(last, estimate::MagUpdate::field_rejected);  // 1/1.3: outside the 15 % gate
}

TEST(MekfFieldGate, WithoutAFieldStrengthTheGateStaysOff) {
  // No calibration, or one without the WMM F (a planar fit flown without GPS): the corrected field's
  // strength is then not known, and refusing on it would leave the heading to the gyro for good.
  EXPECT_EQ(after_settling(estimate::MagCalibration{}, 1.30), estimate::MagUpdate::ok);
  EXPECT_EQ(after_settling(identity_calibration(0.0), 1.30), estimate::MagUpdate::ok);
}

}  // namespace
}  // namespace pointing::estimate_test
