#pragma once
// The payload's star camera as the world sees it (docs/WORLD_MODEL.md "Star camera"): at each
// exposure, from the true attitude of the boresight, what the camera reports — its boresight's ICRS
// place and roll with the camera's noise, a lost-in-space mismatch now and then, or no solution in
// daylight or when the exposure smears. The report is due latency_s after the exposure. Uses the
// world's own sky (sky_truth.hpp), none of the daemon's.
#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include <Eigen/Dense>

#include "tests/bench/world/world_params.hpp"

namespace pointing::bench {

struct StarCameraReport {
  std::int64_t exposure_utc_ns = 0;
  std::int64_t due_utc_ns = 0;  // when the line goes out
  bool solved = false;
  std::string reason;           // when !solved: daylight, smear (the protocol's words)
  bool false_solution = false;  // the world's knowledge: this one is a mismatch
  double ra_deg = 0.0, dec_deg = 0.0, roll_deg = 0.0;
  double sigma_cross_arcsec = 0.0, sigma_roll_arcsec = 0.0;
};

struct StarCameraCounts {
  std::uint64_t exposures = 0, solutions = 0, false_solutions = 0, daylight = 0, smear = 0;
};

class StarCameraModel {
 public:
  StarCameraModel(const StarCameraParams& params, std::uint64_t seed);
  // Whether an exposure falls at this instant (the world's UTC): one every 1/rate_hz.
  bool exposure_due(std::int64_t utc_ns) const;
  // The exposure at utc_ns of a camera whose boresight frame (+x the optical axis) is r_boresight_to_ned,
  // turning at rate_rps (inertial, in that frame), at a geodetic place.
  StarCameraReport expose(std::int64_t utc_ns, const Eigen::Matrix3d& r_boresight_to_ned,
                          const Eigen::Vector3d& rate_rps, double lat_deg, double lon_deg, double height_m);
  // How fast the fastest star in the field moves across the sky during the exposure: a turn across
  // the boresight moves every star at its rate, a roll about it moves a star at the field's edge
  // by the rate times the sine of the half field.
  static double image_rate_rps(const Eigen::Vector3d& rate_rps, double field_deg);
  const StarCameraCounts& counts() const { return counts_; }

 private:
  StarCameraParams params_;
  Eigen::Matrix3d camera_to_boresight_;
  std::mt19937_64 rng_;
  std::int64_t next_exposure_utc_ns_ = -1;
  StarCameraCounts counts_;
};

}  // namespace pointing::bench
