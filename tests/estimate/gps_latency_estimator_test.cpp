// The receiver's latency learned in flight (gps_latency_estimator.hpp), through the GPS velocity
// reference that feeds it: a swinging gondola whose receiver is later than configured, a still one,
// and a glitch.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "daemon/estimate/gps_velocity_reference.hpp"
#include "tests/estimate/test_seed.hpp"

namespace pointing::estimate_test {
namespace {

using estimate::GpsVelocityReference;
using estimate::MekfConfig;

constexpr std::int64_t kImuStepNs = 5'000'000;
constexpr std::int64_t kFixStepNs = 1'000'000'000;
// Over 200 seeds the lag learned from 90 fixes of this swing scattered by 0.05 s (1σ), its worst
// 0.15 s from the truth: a 0.2 s error is a 0.075 m/s residual at most, under the receiver's noise.
constexpr double kLagToleranceS = 0.2;

// A gondola swinging north at 0.2 Hz (a 6 m train) with a 0.3 m/s velocity amplitude, drifting east.
Eigen::Vector2d swing_velocity_ne_mps(std::int64_t t_ns) {
  const double t_s = 1e-9 * static_cast<double>(t_ns);
  return {0.3 * std::sin(2.0 * std::numbers::pi * 0.2 * t_s), 2.0};
}

struct Flight {
  GpsVelocityReference reference;
  MekfConfig config;
  std::mt19937_64 rng;
  std::normal_distribution<double> receiver_noise{0.0, 0.1};  // per axis, as MekfConfig's default
  std::int64_t t_ns = 0;

  explicit Flight(std::uint64_t seed) : rng(seed) { reference.start(0); }

  // Flies fixes at 1 Hz: the receiver reports the velocity late_ns before each fix's configured epoch.
  // glitch_fix, when reached, adds 5 m/s north to that one fix.
  void fly(int fixes, std::int64_t late_ns, Eigen::Vector2d (*velocity)(std::int64_t), int glitch_fix = -1) {
    for (int k = 0; k < fixes; ++k) {
      for (std::int64_t end = t_ns + kFixStepNs; t_ns < end;) {
        const Eigen::Vector2d before = velocity(t_ns);
        t_ns += kImuStepNs;
        reference.add_increment(velocity(t_ns) - before, t_ns);
      }
      Eigen::Vector2d measured = velocity(t_ns - late_ns);
      measured += Eigen::Vector2d(receiver_noise(rng), receiver_noise(rng));
      if (k == glitch_fix) measured.x() += 5.0;
      reference.accepted(t_ns, measured, config);
    }
  }
};

Eigen::Vector2d still_velocity_ne_mps(std::int64_t /*t_ns*/) { return {0.0, 2.0}; }

TEST(GpsLatencyEstimator, LearnsHowMuchLaterASwingingReceiverIs) {
  Flight f(fresh_seed("gps latency swing"));
  f.fly(90, 500'000'000, swing_velocity_ne_mps);
  EXPECT_NEAR(f.reference.extra_latency_s(), 0.5, kLagToleranceS);
  // Compared at the learned epoch, a noiseless fix differs from the truth's velocity by less than half
  // the receiver's noise.
  const Eigen::Vector2d truth_now = swing_velocity_ne_mps(f.t_ns);
  const auto m =
      f.reference.measure(f.t_ns, swing_velocity_ne_mps(f.t_ns - 500'000'000), truth_now, f.config);
  EXPECT_LT(m.residual.norm(), 0.05);
}

TEST(GpsLatencyEstimator, KeepsTheConfiguredEpochWhenItIsRight) {
  Flight f(fresh_seed("gps latency on time"));
  f.fly(90, 0, swing_velocity_ne_mps);
  EXPECT_NEAR(f.reference.extra_latency_s(), 0.0, kLagToleranceS);
}

TEST(GpsLatencyEstimator, AStillPayloadKeepsTheLagItHas) {
  // Every lag fits a constant velocity alike: nothing to learn, and no lag to get wrong.
  Flight f(fresh_seed("gps latency still"));
  f.fly(120, 500'000'000, still_velocity_ne_mps);
  EXPECT_EQ(f.reference.extra_latency_s(), 0.0);
}

TEST(GpsLatencyEstimator, OneGlitchDoesNotMoveALearnedLag) {
  Flight f(fresh_seed("gps latency glitch"));
  f.fly(60, 500'000'000, swing_velocity_ne_mps);
  ASSERT_NEAR(f.reference.extra_latency_s(), 0.5, kLagToleranceS);
  f.fly(30, 500'000'000, swing_velocity_ne_mps, 0);
  EXPECT_NEAR(f.reference.extra_latency_s(), 0.5, kLagToleranceS);
}

TEST(GpsLatencyEstimator, TooFewPairsLeaveTheConfiguredEpoch) {
  Flight f(fresh_seed("gps latency few"));
  f.fly(9, 500'000'000, swing_velocity_ne_mps);  // eight pairs
  EXPECT_EQ(f.reference.extra_latency_s(), 0.0);
}

}  // namespace
}  // namespace pointing::estimate_test
