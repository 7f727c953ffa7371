// EST-28: GPS velocity aiding. A pendulum pushed at its pivot (a balloon in wind shear) leans with the
// push, and its accelerometer follows the string: it reads "level" whatever the lean. The velocity
// the receiver sees is the push integrated, so with it the lean is observed; without it, it is not.
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "daemon/estimate/frames.hpp"
#include "daemon/estimate/mekf.hpp"
#include "tests/estimate/test_seed.hpp"

namespace pointing::estimate_test {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.80665;
constexpr double kRateHz = 200.0;

struct LeanRun {
  double tilt_rms_deg = 0.0;
  int velocity_updates = 0;
};

// The payload hangs along the string, leaning by φ(t) about north (roll): its specific force is
// (0, 0, −g/cos φ) in its own axes, and its pivot (and it) accelerate east by g·tan φ. Gyro and
// accelerometer with datasheet white noise (MPU-9150: 0.005 °/s/√Hz, 400 µg/√Hz, 42/44 Hz DLPF), the
// field at 75 Hz (HMC5883L, 0.2 µT), the receiver's velocity at 1 Hz with the EM-406A's 0.1 m/s.
LeanRun fly_lean(double lean_amplitude_deg, double lean_freq_hz, double swing_amplitude_deg, bool gps,
                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double gyro_sigma = 0.005 * kDeg * std::sqrt(1.11 * 42.0);
  const double accel_sigma = 400e-6 * kG * std::sqrt(1.11 * 44.0);
  const Eigen::Vector3d field_ned_ut(28.9, -0.8, 34.5);
  const Eigen::Vector3d gyro_bias_rps(0.05 * kDeg, -0.04 * kDeg, 0.03 * kDeg);

  estimate::MekfConfig config;
  config.gps_velocity_aiding = gps;
  estimate::Mekf f(config);
  f.set_declination_rad(std::atan2(field_ned_ut.y(), field_ned_ut.x()));
  f.set_gyro_bias(Eigen::Vector3d::Zero(), 0.1 * kDeg);

  const double dt = 1.0 / kRateHz;
  const double w = 2.0 * std::numbers::pi * lean_freq_hz;
  const double a = lean_amplitude_deg * kDeg;
  const double w_swing = 2.0 * std::numbers::pi * 0.2;  // CONTROL.md §4: the flight train's 0.2 Hz mode
  const double a_swing = swing_amplitude_deg * kDeg;
  double v_east = 0.0;
  const double warmup_s = 60.0, scored_s = 180.0;
  double sum2 = 0.0;
  int n = 0;
  LeanRun run;
  for (int i = 0; i * dt < warmup_s + scored_s; ++i) {
    const double t = i * dt;
    const double phi = a * std::sin(w * t) + a_swing * std::sin(w_swing * t);
    const double phi_dot = a * w * std::cos(w * t) + a_swing * w_swing * std::cos(w_swing * t);
    const Eigen::Quaterniond q_true(Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()));
    ImuSample imu;
    imu.t_mono_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    const Eigen::Vector3d gyro = Eigen::Vector3d(phi_dot, 0.0, 0.0) + gyro_bias_rps +
                                 gyro_sigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    const Eigen::Vector3d accel = Eigen::Vector3d(0.0, 0.0, -kG / std::cos(phi)) +
                                  accel_sigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    imu.gyro_rps = {gyro.x(), gyro.y(), gyro.z()};
    imu.accel_mps2 = {accel.x(), accel.y(), accel.z()};
    imu.temp_c = 25.0;
    f.update_imu(imu);
    v_east += dt * kG * std::tan(phi);
    if (i % 3 == 0) {  // ~67 Hz
      const Eigen::Vector3d m =
          q_true.conjugate() * field_ned_ut + 0.2 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      MagSample mag;
      mag.t_mono_ns = imu.t_mono_ns;
      mag.field_ut = {m.x(), m.y(), m.z()};
      f.update_mag(mag, 0.0);
    }
    if (gps && i % static_cast<int>(kRateHz) == 0) {
      if (f.update_gps_velocity(imu.t_mono_ns, 0.1 * n01(rng), v_east + 0.1 * n01(rng)) ==
          estimate::VelocityUpdate::ok)
        ++run.velocity_updates;
    }
    if (t < warmup_s) continue;
    const Eigen::Quaterniond q_err = f.estimate().q_elev_to_ned * q_true.conjugate();  // NED-frame error
    const Eigen::AngleAxisd err(q_err);
    const Eigen::Vector3d rotvec = err.axis() * err.angle();
    sum2 += rotvec.head<2>().squaredNorm();
    ++n;
  }
  run.tilt_rms_deg = std::sqrt(sum2 / n) / kDeg;
  return run;
}

TEST(MekfGpsVelocity, ASwingingPendulumsLeanIsSeenThroughTheVelocity) {
  const std::uint64_t seed = fresh_seed("lean");
  // A 3° swing at 0.2 Hz (CONTROL.md §4's mode; 2.7 °/s RMS, the turbulent tilt rate is 3.87) on a
  // 0.5° lean at 0.02 Hz (a pivot push of 0.086 m/s² peak: the slow band the bench's turbulent ascent
  // leaves, tests/bench/README.md: 0.29° at 0–0.05 Hz).
  const LeanRun without = fly_lean(0.5, 0.02, 3.0, false, seed);
  const LeanRun with = fly_lean(0.5, 0.02, 3.0, true, seed);
  std::cout << "tilt error RMS: accelerometer only " << without.tilt_rms_deg << "°, with GPS velocity "
            << with.tilt_rms_deg << "° (" << with.velocity_updates << " updates)\n";
  EXPECT_GT(without.tilt_rms_deg, 0.2);  // the lean reads as level
  EXPECT_GT(with.velocity_updates, 230);
  EXPECT_LT(with.tilt_rms_deg, 0.3 * without.tilt_rms_deg);
}

TEST(MekfGpsVelocity, AStillPayloadKeepsItsGravityReference) {
  const std::uint64_t seed = fresh_seed("still");
  const LeanRun without = fly_lean(0.0, 0.02, 0.0, false, seed);
  const LeanRun with = fly_lean(0.0, 0.02, 0.0, true, seed);
  std::cout << "still tilt error RMS: " << without.tilt_rms_deg << "° without, " << with.tilt_rms_deg
            << "° with GPS velocity\n";
  EXPECT_LT(with.tilt_rms_deg, std::max(1.5 * without.tilt_rms_deg, 0.01));
}

TEST(MekfGpsVelocity, AVelocityFarOffIsRejectedAndAPersistentOneRestartsTheStates) {
  estimate::Mekf f;
  ImuSample imu;
  imu.accel_mps2 = {0.0, 0.0, -kG};
  for (int i = 0; i < 400; ++i) {
    imu.t_mono_ns = static_cast<std::int64_t>(i) * 5'000'000;
    f.update_imu(imu);
  }
  EXPECT_EQ(f.update_gps_velocity(imu.t_mono_ns, 3.0, 4.0), estimate::VelocityUpdate::initialised);
  EXPECT_TRUE(f.estimate().velocity_aided);
  EXPECT_NEAR(f.estimate().velocity_ne_mps.y(), 4.0, 1e-9);
  const double tilt_before = f.estimate().sigma_tilt_rad;
  // A 20 m/s jump is a glitch: rejected, the attitude untouched; after five in a row, a restart.
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(f.update_gps_velocity(imu.t_mono_ns, 23.0, 4.0), estimate::VelocityUpdate::rejected);
  EXPECT_DOUBLE_EQ(f.estimate().sigma_tilt_rad, tilt_before);
  EXPECT_EQ(f.update_gps_velocity(imu.t_mono_ns, 23.0, 4.0), estimate::VelocityUpdate::rejected);
  EXPECT_FALSE(f.estimate().velocity_aided);
  EXPECT_EQ(f.update_gps_velocity(imu.t_mono_ns, 23.0, 4.0), estimate::VelocityUpdate::initialised);
  // Non-finite input names nothing and changes nothing.
  EXPECT_EQ(f.update_gps_velocity(imu.t_mono_ns, std::nan(""), 4.0), estimate::VelocityUpdate::rejected);
  // Off: nothing is taken.
  estimate::MekfConfig off;
  off.gps_velocity_aiding = false;
  estimate::Mekf g(off);
  g.update_imu(imu);
  EXPECT_EQ(g.update_gps_velocity(imu.t_mono_ns, 3.0, 4.0), estimate::VelocityUpdate::disabled);
}

TEST(MekfGpsVelocity, AReceiverSilentForLongParksTheStates) {
  estimate::Mekf f;
  ImuSample imu;
  imu.accel_mps2 = {0.0, 0.0, -kG};
  imu.t_mono_ns = 0;
  f.update_imu(imu);
  EXPECT_EQ(f.update_gps_velocity(0, 1.0, 0.0), estimate::VelocityUpdate::initialised);
  for (int i = 1; i <= 1200; ++i) {  // 6 s at 200 Hz, no fix
    imu.t_mono_ns = static_cast<std::int64_t>(i) * 5'000'000;
    f.update_imu(imu);
  }
  EXPECT_FALSE(f.estimate().velocity_aided);
}

}  // namespace
}  // namespace pointing::estimate_test
