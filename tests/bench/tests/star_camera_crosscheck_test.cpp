// BENCH-15 (README.md): the world's star camera and the daemon's reading of it agree. The world turns
// a true boresight attitude into the camera's ICRS place and roll with its own sky; the daemon turns
// them back into an attitude with its own (daemon/app/star_solution_feed.*). Without noise the two
// must meet well inside the camera's own 30" noise: within 10" across the boresight (the world's and
// the daemon's refraction models differ by several arcseconds low on the ground, ~6" at 20°
// elevation from 1 km) and 10" in roll, at float and on the ground. This test links both.
#include <gtest/gtest.h>

#include <cmath>

#include "daemon/app/star_solution_feed.hpp"
#include "daemon/common/angles.hpp"
#include "daemon/sky/observed.hpp"
#include "tests/bench/world/scenario.hpp"
#include "tests/bench/world/star_camera_model.hpp"

namespace pointing::bench {
namespace {

Eigen::Matrix3d boresight_frame(double az_deg, double el_deg, double roll_deg) {
  return (Eigen::AngleAxisd(az_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(el_deg * kDegToRad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kDegToRad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(StarCameraCrosscheck, DaemonRecoversTheWorldsBoresightAttitude) {
  StarCameraParams p;
  p.noise_arcsec = 1e-6;
  p.false_solution_fraction = 0.0;
  p.max_rate_dps = 1.0;
  const std::int64_t utc = utc_ns(2026, 6, 18, 18, 30, 0);
  const double lat = 13.11277, lon = 77.8113;
  for (const double height_m : {30'000.0, 1'030.0}) {
    for (const auto& [az, el, roll] :
         {std::tuple{60.0, 55.0, 0.0}, {200.0, 20.0, 7.0}, {330.0, 75.0, -40.0}}) {
      StarCameraModel camera(p, 1);
      const Eigen::Matrix3d truth = boresight_frame(az, el, roll);
      const StarCameraReport r = camera.expose(utc, truth, Eigen::Vector3d::Zero(), lat, lon, height_m);
      ASSERT_TRUE(r.solved) << r.reason;
      drivers::starcam::StarcamReport report;
      report.solved = true;
      report.t_exposure_utc_ns = r.exposure_utc_ns;
      report.ra_deg = r.ra_deg;
      report.dec_deg = r.dec_deg;
      report.roll_deg = r.roll_deg;
      const sky::Site site{lat, lon, height_m};
      const auto q = app::camera_attitude_ned(
          report,
          [&](const sky::TargetSpec& spec, std::int64_t t) -> Result<sky::ObservedPlace, std::string> {
            auto place = sky::observe(spec, t, site, sky::Weather{});
            if (!place) return Unexpected(std::string("astrometry failed"));
            return *place;
          });
      ASSERT_TRUE(q.has_value()) << q.error();
      const Eigen::AngleAxisd err(Eigen::Quaterniond(truth).conjugate() * *q);
      const Eigen::Vector3d e =
          err.axis() * err.angle() * kRadToDeg / kArcsecToDeg;  // arcsec, boresight frame
      EXPECT_LT(e.tail<2>().norm(), 10.0)
          << "across the boresight, az " << az << " el " << el << " h " << height_m;
      EXPECT_LT(std::abs(e.x()), 10.0) << "roll, az " << az << " el " << el << " h " << height_m;
    }
  }
}

TEST(StarCameraModel, NoSolutionInDaylightOrWhenSmeared) {
  StarCameraParams p;
  const double lat = 13.11277, lon = 77.8113;
  StarCameraModel camera(p, 2);
  const Eigen::Matrix3d up = boresight_frame(0.0, 60.0, 0.0);
  const std::int64_t day = utc_ns(2026, 6, 18, 6, 30, 0), night = utc_ns(2026, 6, 18, 18, 30, 0);
  const Eigen::Vector3d still = Eigen::Vector3d::Zero();
  EXPECT_EQ(camera.expose(day, up, still, lat, lon, 30'000.0).reason, "daylight");
  const Eigen::Vector3d across(0.0, 0.6 * kDegToRad, 0.0), slow_across(0.0, 0.1 * kDegToRad, 0.0);
  EXPECT_EQ(camera.expose(night, up, across, lat, lon, 30'000.0).reason, "smear");
  EXPECT_TRUE(camera.expose(night, up, slow_across, lat, lon, 30'000.0).solved);
}

TEST(StarCameraModel, ARollSmearsOnlyTheFieldsEdge) {
  // About the boresight a star 5° out (a 10° field) moves at sin 5° of the roll rate: 5 °/s of roll
  // streaks it at 0.44 °/s, inside the 0.5 °/s limit; 6 °/s does not.
  StarCameraParams p;
  const double lat = 13.11277, lon = 77.8113;
  StarCameraModel camera(p, 3);
  const Eigen::Matrix3d up = boresight_frame(0.0, 60.0, 0.0);
  const std::int64_t night = utc_ns(2026, 6, 18, 18, 30, 0);
  EXPECT_NEAR(StarCameraModel::image_rate_rps(Eigen::Vector3d(1.0, 0.0, 0.0), 10.0),
              std::sin(5.0 * kDegToRad), 1e-12);
  EXPECT_NEAR(StarCameraModel::image_rate_rps(Eigen::Vector3d(0.0, 0.3, 0.4), 10.0), 0.5, 1e-12);
  EXPECT_TRUE(
      camera.expose(night, up, Eigen::Vector3d(5.0 * kDegToRad, 0.0, 0.0), lat, lon, 30'000.0).solved);
  EXPECT_EQ(camera.expose(night, up, Eigen::Vector3d(6.0 * kDegToRad, 0.0, 0.0), lat, lon, 30'000.0).reason,
            "smear");
}

}  // namespace
}  // namespace pointing::bench
