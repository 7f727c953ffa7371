// The star camera as a reference (daemon/estimate/README.md, EST-35, EST-36): the residual's sign, the
// exposure-time alignment through the increment ring, the gate against a lost-in-space mismatch, the
// reopen after consistent refusals, and, in the filter, the heading bias a wrong declination leaves
// removed by the camera.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "daemon/common/angles.hpp"
#include "daemon/estimate/frames.hpp"
#include "daemon/estimate/mekf.hpp"
#include "daemon/estimate/star_camera_reference.hpp"
#include "tests/estimate/test_seed.hpp"

namespace pointing::estimate_test {
namespace {

using estimate::StarAttitude;
using estimate::StarCameraConfig;
using estimate::StarCameraReference;
using estimate::StarUpdate;

constexpr double kArcsecToRad = kArcsecToDeg * kDegToRad;
constexpr double kG = 9.80665;

StarAttitude solution_of(const Eigen::Quaterniond& q_camera_to_ned, std::int64_t t_ns,
                         double sigma_arcsec = 30.0) {
  StarAttitude s;
  s.t_exposure_mono_ns = t_ns;
  const Eigen::Quaterniond q = q_camera_to_ned.normalized();
  s.q_camera_to_ned_wxyz = {q.w(), q.x(), q.y(), q.z()};
  s.sigma_cross_rad = sigma_arcsec * kArcsecToRad;
  s.sigma_roll_rad = 6.0 * sigma_arcsec * kArcsecToRad;
  return s;
}

TEST(StarCameraReference, ResidualIsTheTurnFromTheEstimateToTheSolution) {
  StarCameraReference ref;
  ref.add_increment(Eigen::Quaterniond::Identity(), 1'000'000'000);
  const Eigen::Quaterniond q_hat = estimate::rot_z(0.3);
  // The true attitude is the estimate turned by +0.01 rad about its own z: q_true = q̂ ⊗ δq(δθ).
  const Eigen::Quaterniond q_true = q_hat * estimate::rot_z(0.01);
  StarCameraConfig config;
  config.alignment_sigma_rad = 0.0;  // the camera's own noise alone
  const auto m =
      ref.measure(solution_of(q_true, 1'000'000'000), Eigen::Quaterniond::Identity(), q_hat, config);
  EXPECT_NEAR(m.residual.z(), 0.01, 1e-9);
  EXPECT_NEAR(m.residual.head<2>().norm(), 0.0, 1e-9);
  EXPECT_TRUE(m.h.isIdentity());
  // The camera's roll (about its x) is the loose axis of R.
  EXPECT_GT(m.r(0, 0), 30.0 * m.r(1, 1));
}

TEST(StarCameraReference, CameraAlignmentIsTakenOut) {
  StarCameraReference ref;
  ref.add_increment(Eigen::Quaterniond::Identity(), 0);
  StarCameraConfig config;
  config.q_camera_to_elev = estimate::rot_y(0.5 * kDegToRad);
  const Eigen::Quaterniond q_elev = estimate::rot_z(1.0) * estimate::rot_y(0.4);
  const auto m = ref.measure(solution_of(q_elev * config.q_camera_to_elev, 0), Eigen::Quaterniond::Identity(),
                             q_elev, config);
  EXPECT_LT(m.residual.norm(), 1e-9);
}

TEST(StarCameraReference, SolutionIsComparedAtItsExposureTime) {
  // A turn at 10 °/s about z; the solution of the attitude 0.8 s ago arrives now.
  StarCameraReference ref;
  const double rate_rps = 10.0 * kDegToRad;
  const double dt_s = 0.002;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_at_exposure = q;
  const std::int64_t t_exposure_ns = 1'200'000'000;
  for (int i = 1; i <= 1000; ++i) {
    const Eigen::Quaterniond dq = estimate::quat_exp(Eigen::Vector3d(0.0, 0.0, rate_rps * dt_s));
    q = q * dq;
    const std::int64_t t_ns = static_cast<std::int64_t>(i) * 2'000'000;
    ref.add_increment(dq, t_ns);
    if (t_ns == t_exposure_ns) q_at_exposure = q;
  }
  Eigen::Quaterniond delta;
  ASSERT_TRUE(ref.increment_since(t_exposure_ns, delta));
  EXPECT_NEAR(Eigen::AngleAxisd(delta).angle(), 0.8 * rate_rps, 1e-9);
  const auto m = ref.measure(solution_of(q_at_exposure, t_exposure_ns), delta, q, {});
  EXPECT_LT(m.residual.norm(), 1e-9);
  // Against the state now without the alignment it would be 8° off.
  const auto stale =
      ref.measure(solution_of(q_at_exposure, t_exposure_ns), Eigen::Quaterniond::Identity(), q, {});
  EXPECT_NEAR(stale.residual.norm(), 8.0 * kDegToRad, 1e-6);
  // An exposure older than the ring cannot be placed; one from well in the future neither.
  EXPECT_FALSE(ref.increment_since(-1'000'000'000, delta));
  EXPECT_FALSE(ref.increment_since(3'000'000'000, delta));
}

TEST(StarCameraReference, OnlyConsistentRefusalsAskForAReopen) {
  StarCameraReference ref;
  StarCameraConfig config;
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * std::pow(30.0 * kArcsecToRad, 2);
  // Lost-in-space mismatches land degrees apart: never a reopen.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 50; ++i) {
    EXPECT_FALSE(ref.gated(Eigen::Vector3d(u(rng), u(rng), u(rng)) * kDegToRad, r, config));
  }
  // The filter 0.4° off in heading: three refusals that agree.
  const Eigen::Vector3d off(0.0, 0.0, 0.4 * kDegToRad);
  EXPECT_FALSE(ref.gated(off, r, config));
  EXPECT_FALSE(ref.gated(off, r, config));
  EXPECT_TRUE(ref.gated(off, r, config));
  EXPECT_EQ(ref.counters().gated, 53u);
}

// A still payload pointing at az 40°, el 30°: IMU at 200 Hz with the MPU-9150's noise, the HMC5883L
// at 50 Hz, and a declination 0.5° wrong (a regional anomaly the WMM does not hold). The star camera
// at 1 Hz, 30″, its solutions arriving 0.4 s after the exposure.
// While the camera holds the attitude the gyro carries it between 1 Hz solutions, and the tilt
// about the boresight rests on the camera's roll (6x looser than across it). Over 250 seeds the
// end-of-run errors of the three runs below were: tilt median 0.017°, 99th percentile 0.056-0.060°,
// largest 0.068°; heading median 0.009°, 99th percentile 0.035-0.038°, largest 0.041°. The bounds
// leave a third over the largest; without the camera the errors are 0.2-0.5°.
constexpr double kHeldTiltBoundDeg = 0.09;
constexpr double kHeldHeadingBoundDeg = 0.06;

struct StillRun {
  double heading_error_deg = 0.0;
  double tilt_error_deg = 0.0;
  estimate::StarCameraCounters counters{};
};

// accel_mount_deg: the accelerometer turned this far about the elevation frame's y (its mounting
// against the boresight, which no IMU calibration sees), so gravity reads a tilt that is not there.
StillRun fly_still(bool star_camera, double false_fraction, double duration_s, std::uint64_t seed,
                   double accel_mount_deg = 0.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double rate_hz = 200.0;
  const double gyro_sigma = 0.005 * kDegToRad * std::sqrt(1.11 * 42.0);
  const double accel_sigma = 400e-6 * kG * std::sqrt(1.11 * 44.0);
  const Eigen::Vector3d field_ned_ut(28.9, -0.8, 34.5);
  const Eigen::Vector3d gyro_bias_rps(0.02 * kDegToRad, -0.03 * kDegToRad, 0.02 * kDegToRad);
  const Eigen::Quaterniond q_true = estimate::rot_z(40.0 * kDegToRad) * estimate::rot_y(30.0 * kDegToRad);

  estimate::MekfConfig config;
  config.rest_detection = false;  // a balloon's payload is never still enough; the gyro carries it
  estimate::Mekf f(config);
  f.set_declination_rad(std::atan2(field_ned_ut.y(), field_ned_ut.x()) + 0.5 * kDegToRad);
  f.set_gyro_bias(Eigen::Vector3d::Zero(), 0.05 * kDegToRad);
  const std::int64_t latency_ns = 400'000'000;
  std::int64_t next_exposure_ns = 2'000'000'000;
  std::vector<StarAttitude> in_flight;
  for (int i = 0; i < duration_s * rate_hz; ++i) {
    const std::int64_t t_ns = static_cast<std::int64_t>(i) * 5'000'000;
    ImuSample imu;
    imu.t_mono_ns = t_ns;
    const Eigen::Vector3d gyro = gyro_bias_rps + gyro_sigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    const Eigen::Vector3d accel =
        estimate::rot_y(accel_mount_deg * kDegToRad) * (q_true.conjugate() * Eigen::Vector3d(0.0, 0.0, -kG)) +
        accel_sigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    imu.gyro_rps = {gyro.x(), gyro.y(), gyro.z()};
    imu.accel_mps2 = {accel.x(), accel.y(), accel.z()};
    imu.temp_c = 25.0;
    f.update_imu(imu);
    if (i % 4 == 0) {
      // The magnetometer rides the azimuth frame: with the elevation joint at 30° it is level.
      const Eigen::Quaterniond q_az = estimate::rot_z(40.0 * kDegToRad);
      const Eigen::Vector3d m =
          q_az.conjugate() * field_ned_ut + 0.2 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      MagSample mag;
      mag.t_mono_ns = t_ns;
      mag.field_ut = {m.x(), m.y(), m.z()};
      f.update_mag(mag, 30.0 * kDegToRad);
    }
    if (star_camera && t_ns == next_exposure_ns) {
      const double s = 30.0 * kArcsecToRad;
      Eigen::Quaterniond q_seen =
          q_true * estimate::quat_exp(Eigen::Vector3d(6.0 * s * n01(rng), s * n01(rng), s * n01(rng)));
      if (u01(rng) < false_fraction) {
        q_seen = estimate::quat_exp(Eigen::Vector3d(n01(rng), n01(rng), n01(rng)) * 0.3) * q_seen;
      }
      in_flight.push_back(solution_of(q_seen, t_ns));
      next_exposure_ns += 1'000'000'000;
    }
    if (!in_flight.empty() && t_ns >= in_flight.front().t_exposure_mono_ns + latency_ns) {
      f.update_star_camera(in_flight.front());
      in_flight.erase(in_flight.begin());
    }
  }
  const auto e = f.estimate();
  const Eigen::Quaterniond q_err = e.q_elev_to_ned * q_true.conjugate();  // NED-frame error
  const Eigen::AngleAxisd err(q_err);
  const Eigen::Vector3d v = err.axis() * err.angle();
  return {std::abs(v.z()) / kDegToRad, v.head<2>().norm() / kDegToRad, e.star_camera};
}

TEST(MekfStarCamera, RemovesTheHeadingBiasOfAWrongDeclination) {
  const std::uint64_t seed = fresh_seed("MekfStarCamera.RemovesTheHeadingBiasOfAWrongDeclination");
  const StillRun without = fly_still(false, 0.0, 60.0, seed);
  const StillRun with = fly_still(true, 0.0, 60.0, seed);
  EXPECT_GT(without.heading_error_deg, 0.3) << "the magnetometer alone must show the anomaly";
  EXPECT_LT(with.heading_error_deg, kHeldHeadingBoundDeg);
  EXPECT_LT(with.tilt_error_deg, kHeldTiltBoundDeg);
  EXPECT_GE(with.counters.applied, 50u);
}

// While the camera's solutions come, the gravity reference rests like the compass: the
// accelerometer's mounting is a bias its white-noise model cannot carry, and between solutions it
// would pull the tilt off by that bias until the gate refused the camera.
TEST(MekfStarCamera, HoldsTheTiltAgainstAMisalignedAccelerometer) {
  const std::uint64_t seed = fresh_seed("MekfStarCamera.HoldsTheTiltAgainstAMisalignedAccelerometer");
  const StillRun without = fly_still(false, 0.0, 60.0, seed, 0.3);
  const StillRun with = fly_still(true, 0.0, 60.0, seed, 0.3);
  std::printf("tilt %.4f deg without the camera, %.4f with; heading %.4f with\n", without.tilt_error_deg,
              with.tilt_error_deg, with.heading_error_deg);
  EXPECT_GT(without.tilt_error_deg, 0.2) << "the accelerometer alone must show its mounting";
  EXPECT_LT(with.tilt_error_deg, kHeldTiltBoundDeg);
  EXPECT_LT(with.heading_error_deg, kHeldHeadingBoundDeg);
  EXPECT_LE(with.counters.reopened, 1u);
}

TEST(MekfStarCamera, FalseSolutionsAreGatedAndCounted) {
  const StillRun run =
      fly_still(true, 0.2, 60.0, fresh_seed("MekfStarCamera.FalseSolutionsAreGatedAndCounted"));
  std::printf("gated %u, reopened %u; heading %.4f deg, tilt %.4f\n", run.counters.gated,
              run.counters.reopened, run.heading_error_deg, run.tilt_error_deg);
  EXPECT_GT(run.counters.gated, 4u);
  // One reopen at most: the first solutions find the compass's heading 0.5° off, and agree on it.
  // The mismatches, degrees apart from each other, never ask for one.
  EXPECT_LE(run.counters.reopened, 1u);
  EXPECT_LT(run.heading_error_deg, kHeldHeadingBoundDeg);
  EXPECT_LT(run.tilt_error_deg, kHeldTiltBoundDeg);
}

// The sky rests the compass and the gravity reference while solutions come, refused ones too; but a
// camera that is only ever refused (every solution lost in space) gives them back after three
// hold-offs, rather than leave the attitude to the gyro alone.
TEST(StarCameraReference, OnlyRefusedSolutionsGiveTheOtherReferencesBack) {
  StarCameraReference ref;
  StarCameraConfig config;
  config.holdoff_s = 10.0;
  constexpr std::int64_t kS = 1'000'000'000;
  EXPECT_FALSE(ref.holds_attitude(0, config)) << "nothing applied yet";
  ref.seen(kS);
  ref.applied(Eigen::Vector3d::Zero(), kS);
  EXPECT_TRUE(ref.holds_attitude(2 * kS, config));
  for (std::int64_t t = 2; t <= 45; ++t) ref.seen(t * kS);  // refused, one a second
  EXPECT_TRUE(ref.holds_attitude(30 * kS, config));
  EXPECT_FALSE(ref.holds_attitude(32 * kS, config)) << "30 s without an applied solution";
  ref.applied(Eigen::Vector3d::Zero(), 45 * kS);
  EXPECT_TRUE(ref.holds_attitude(46 * kS, config));
  EXPECT_FALSE(ref.holds_attitude(56 * kS, config)) << "no solution at all for the hold-off";
}

TEST(MekfStarCamera, OneFalseSolutionDoesNotMoveTheEstimate) {
  estimate::Mekf f;
  ImuSample imu;
  imu.accel_mps2 = {0.0, 0.0, -kG};
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  // Ten seconds of good solutions (the first gives the heading: there is no magnetometer here).
  for (int i = 0; i < 2000; ++i) {
    imu.t_mono_ns = static_cast<std::int64_t>(i) * 5'000'000;
    f.update_imu(imu);
    if (i % 200 == 100) f.update_star_camera(solution_of(level, imu.t_mono_ns - 50'000'000));
  }
  ASSERT_GE(f.estimate().star_camera.applied, 9u);
  const Eigen::Quaterniond before = f.estimate().q_elev_to_ned;
  // The sky's answer 3° away: refused, not applied.
  const Eigen::Quaterniond wrong = level * estimate::rot_x(3.0 * kDegToRad);
  EXPECT_EQ(f.update_star_camera(solution_of(wrong, imu.t_mono_ns - 100'000'000)), StarUpdate::gated);
  EXPECT_LT(before.angularDistance(f.estimate().q_elev_to_ned), 1e-12);
  EXPECT_EQ(f.estimate().star_camera.gated, 1u);
  EXPECT_NEAR(f.estimate().star_camera.last_residual_rad, 3.0 * kDegToRad, 1e-3);
  // Too old for the ring: counted, not applied.
  EXPECT_EQ(f.update_star_camera(solution_of(level, imu.t_mono_ns - 9'000'000'000)), StarUpdate::too_old);
  EXPECT_EQ(f.estimate().star_camera.too_old, 1u);
}

TEST(StarCameraReference, OutcomesAreNamedAsTelemetryLogsThem) {
  using estimate::StarUpdate;
  EXPECT_STREQ(to_string(StarUpdate::applied), "applied");
  EXPECT_STREQ(to_string(StarUpdate::gated), "gated");
  EXPECT_STREQ(to_string(StarUpdate::reopened), "reopened");
  EXPECT_STREQ(to_string(StarUpdate::too_old), "too_old");
  for (StarUpdate u : {StarUpdate::not_initialised, StarUpdate::bad_input, StarUpdate::unsupported}) {
    EXPECT_STREQ(to_string(u), "not_used");
  }
}

}  // namespace
}  // namespace pointing::estimate_test
