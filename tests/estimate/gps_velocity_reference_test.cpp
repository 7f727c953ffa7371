// The GPS velocity reference: the velocity at a fix's time from the history, the measurement, its
// gate, the timeout and the restart after repeated rejections.
#include <gtest/gtest.h>

#include "daemon/estimate/gps_velocity_reference.hpp"

namespace pointing::estimate_test {
namespace {

using estimate::GpsVelocityReference;
using estimate::MekfConfig;

constexpr std::int64_t kStepNs = 5'000'000;

TEST(GpsVelocityReference, VelocityAtAFixTimeTakesOutWhatCameSince) {
  GpsVelocityReference g;
  g.start(0);
  // 1 m/s² north for 1 s: the velocity now is 1 m/s more than at the start.
  Eigen::Vector2d v_now(0.0, 0.0);
  for (int i = 1; i <= 200; ++i) {
    const Eigen::Vector2d dv(0.005, 0.0);
    v_now += dv;
    g.add_increment(dv, i * kStepNs);
  }
  EXPECT_TRUE(g.velocity_at(1'000'000'000, v_now).isApprox(v_now));
  EXPECT_NEAR(g.velocity_at(500'000'000, v_now).x(), 0.5, 1e-9);
  EXPECT_NEAR(g.velocity_at(250'000'000, v_now).x(), 0.25, 1e-9);
}

TEST(GpsVelocityReference, MeasurementAndGate) {
  const MekfConfig c;
  GpsVelocityReference g;
  g.start(0);
  const auto m = g.measure(0, Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(0.5, 2.5), c);
  EXPECT_TRUE(m.residual.isApprox(Eigen::Vector2d(0.5, -0.5)));
  EXPECT_TRUE(m.h.isIdentity());
  EXPECT_TRUE(
      m.r.isApprox(Eigen::Matrix2d::Identity() * c.gps_velocity_sigma_mps * c.gps_velocity_sigma_mps));
  EXPECT_EQ(m.gate.kind, estimate::mekf::Gate::Kind::mahalanobis);
  EXPECT_EQ(m.gate.floor, c.gps_velocity_gate_floor_mps);
}

TEST(GpsVelocityReference, TimesOutAndRestartsAfterRepeatedRejections) {
  const MekfConfig c;
  GpsVelocityReference g;
  EXPECT_FALSE(g.tracking());
  g.start(1'000'000'000);
  EXPECT_TRUE(g.tracking());
  EXPECT_FALSE(g.timed_out(1'000'000'000 + static_cast<std::int64_t>(c.gps_velocity_timeout_s * 1e9), c));
  EXPECT_TRUE(g.timed_out(1'000'000'001 + static_cast<std::int64_t>(c.gps_velocity_timeout_s * 1e9), c));
  for (int i = 1; i < c.gps_velocity_reinit_after_rejects; ++i) EXPECT_FALSE(g.rejected(c));
  EXPECT_TRUE(g.rejected(c));
  g.accepted(2'000'000'000, Eigen::Vector2d::Zero(), c);  // an accepted fix starts the count over and moves the timeout
  EXPECT_FALSE(g.rejected(c));
  EXPECT_FALSE(g.timed_out(2'000'000'000 + static_cast<std::int64_t>(c.gps_velocity_timeout_s * 1e9), c));
  g.park();
  EXPECT_FALSE(g.tracking());
}

}  // namespace
}  // namespace pointing::estimate_test
