#include "tests/bench/world/star_camera_model.hpp"

#include <cmath>

#include "daemon/common/angles.hpp"
#include "tests/bench/world/sky_truth.hpp"
#include "tests/models/disturbance/disturbance.hpp"

namespace pointing::bench {
namespace {

constexpr double kArcsecToRad = kArcsecToDeg * kDegToRad;
// The roll's second point on the sky, along the camera's up (−z) axis from the boresight.
constexpr double kRollPointRad = 0.5 * kDegToRad;

Eigen::Vector3d azel_of(const Eigen::Vector3d& ned, double& az_deg, double& el_deg) {
  az_deg = wrap_360_deg(std::atan2(ned.y(), ned.x()) * kRadToDeg);
  el_deg = std::asin(std::clamp(-ned.z(), -1.0, 1.0)) * kRadToDeg;
  return ned;
}

// Position angle (north through east) of point 2 as seen from point 1, on the sphere.
double position_angle_deg(double ra1_deg, double dec1_deg, double ra2_deg, double dec2_deg) {
  const double d1 = dec1_deg * kDegToRad, d2 = dec2_deg * kDegToRad;
  const double dra = (ra2_deg - ra1_deg) * kDegToRad;
  return std::atan2(std::sin(dra) * std::cos(d2),
                    std::cos(d1) * std::sin(d2) - std::sin(d1) * std::cos(d2) * std::cos(dra)) *
         kRadToDeg;
}

Eigen::Matrix3d rotation_of(const Eigen::Vector3d& rotvec_rad) {
  const double a = rotvec_rad.norm();
  if (a == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, rotvec_rad / a).toRotationMatrix();
}

}  // namespace

StarCameraModel::StarCameraModel(const StarCameraParams& params, std::uint64_t seed)
    : params_(params),
      camera_to_boresight_(small_rotation(params.alignment_error_deg)),
      rng_(disturbance::mix_seed(seed, 60)) {}

bool StarCameraModel::exposure_due(std::int64_t utc_ns) const {
  return params_.enabled && (next_exposure_utc_ns_ < 0 || utc_ns >= next_exposure_utc_ns_);
}

double StarCameraModel::image_rate_rps(const Eigen::Vector3d& rate_rps, double field_deg) {
  return std::hypot(rate_rps.y(), rate_rps.z()) +
         std::abs(rate_rps.x()) * std::sin(0.5 * field_deg * kDegToRad);
}

StarCameraReport StarCameraModel::expose(std::int64_t utc_ns, const Eigen::Matrix3d& r_boresight_to_ned,
                                         const Eigen::Vector3d& rate_rps, double lat_deg, double lon_deg,
                                         double height_m) {
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / params_.rate_hz));
  next_exposure_utc_ns_ = (next_exposure_utc_ns_ < 0 ? utc_ns : next_exposure_utc_ns_) + period_ns;
  ++counts_.exposures;
  StarCameraReport r;
  r.exposure_utc_ns = utc_ns;
  r.due_utc_ns = utc_ns + static_cast<std::int64_t>(std::llround(params_.latency_s * 1e9));
  const auto sun = observed_place(WorldTarget::of_body(WorldBody::sun), utc_ns, lat_deg, lon_deg, height_m);
  if (!sun || sun->el_deg > params_.sun_limit_deg) {
    r.reason = "daylight";
    ++counts_.daylight;
    return r;
  }
  if (image_rate_rps(rate_rps, params_.field_deg) * kRadToDeg > params_.max_rate_dps) {
    r.reason = "smear";
    ++counts_.smear;
    return r;
  }
  std::normal_distribution<double> n01(0.0, 1.0);
  const double sigma_rad = params_.noise_arcsec * kArcsecToRad;
  const double roll_sigma_rad = params_.roll_noise_factor * sigma_rad;
  // The camera's error: about its own axes, roll (x) loosest.
  const Eigen::Matrix3d noise =
      rotation_of(Eigen::Vector3d(roll_sigma_rad * n01(rng_), sigma_rad * n01(rng_), sigma_rad * n01(rng_)));
  Eigen::Matrix3d seen = r_boresight_to_ned * camera_to_boresight_ * noise;
  if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < params_.false_solution_fraction) {
    // A lost-in-space mismatch: a confident match to the wrong patch of sky, anywhere.
    const Eigen::Quaterniond q(n01(rng_), n01(rng_), n01(rng_), n01(rng_));
    seen = q.normalized().toRotationMatrix();
    r.false_solution = true;
    ++counts_.false_solutions;
  }
  double az = 0.0, el = 0.0, az2 = 0.0, el2 = 0.0;
  const Eigen::Vector3d x = seen.col(0);
  const Eigen::Vector3d up = -seen.col(2);
  azel_of(x, az, el);
  azel_of(std::cos(kRollPointRad) * x + std::sin(kRollPointRad) * up, az2, el2);
  const auto bore = icrs_of_observed(az, el, utc_ns, lat_deg, lon_deg, height_m);
  const auto roll_point = icrs_of_observed(az2, el2, utc_ns, lat_deg, lon_deg, height_m);
  if (!bore || !roll_point) {
    r.reason = "unknown";
    return r;
  }
  r.solved = true;
  r.ra_deg = bore->ra_deg;
  r.dec_deg = bore->dec_deg;
  r.roll_deg = position_angle_deg(bore->ra_deg, bore->dec_deg, roll_point->ra_deg, roll_point->dec_deg);
  r.sigma_cross_arcsec = params_.noise_arcsec;
  r.sigma_roll_arcsec = params_.roll_noise_factor * params_.noise_arcsec;
  ++counts_.solutions;
  return r;
}

}  // namespace pointing::bench
