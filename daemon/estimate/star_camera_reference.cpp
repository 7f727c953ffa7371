#include "daemon/estimate/star_camera_reference.hpp"

#include <algorithm>
#include <cmath>

#include "daemon/common/angles.hpp"

namespace pointing::estimate {
namespace {

// log of a unit quaternion as a rotation vector, the shorter way round.
Eigen::Vector3d quat_log(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return v * (2.0 * std::atan2(s, q.w()) / s);
}

// Two refused solutions closer than this are one attitude whatever their noise says: lost-in-space
// mismatches land degrees apart, a filter that is wrong by a fixed offset gives the same residual.
constexpr double kConsistencyFloorRad = 0.05 * kDegToRad;

}  // namespace

void StarCameraReference::add_increment(const Eigen::Quaterniond& dq, std::int64_t t_ns) {
  integral_ = (integral_ * dq).normalized();
  newest_ns_ = t_ns;
  const std::size_t n = history_.size();
  if (history_count_ > 0 && t_ns - history_[(history_next_ + n - 1) % n].t_ns < kHistoryStepNs) return;
  history_[history_next_] = Point{t_ns, integral_};
  history_next_ = (history_next_ + 1) % n;
  history_count_ = std::min(history_count_ + 1, n);
}

bool StarCameraReference::increment_since(std::int64_t t_ns, Eigen::Quaterniond& delta) const {
  const std::size_t n = history_.size();
  if (history_count_ == 0) return false;
  if (t_ns > newest_ns_) {
    // Later than the newest IMU step by less than a history step (the camera's clock runs a little
    // ahead of the IMU's delivery): no turn yet. More than that is an exposure from the future.
    delta = Eigen::Quaterniond::Identity();
    return t_ns - newest_ns_ <= kHistoryStepNs;
  }
  Point after{newest_ns_, integral_};
  for (std::size_t i = 0; i < history_count_; ++i) {
    const Point& before = history_[(history_next_ + n - 1 - i) % n];
    if (before.t_ns <= t_ns) {
      const double span = static_cast<double>(after.t_ns - before.t_ns);
      const double u = span > 0.0 ? static_cast<double>(t_ns - before.t_ns) / span : 1.0;
      const Eigen::Quaterniond then = before.integral.slerp(u, after.integral);
      delta = (then.conjugate() * integral_).normalized();
      return true;
    }
    after = before;
  }
  return false;
}

Eigen::Quaterniond StarCameraReference::measured_now(const StarAttitude& s, const Eigen::Quaterniond& delta,
                                                     const StarCameraConfig& config) const {
  const auto& w = s.q_camera_to_ned_wxyz;
  const Eigen::Quaterniond q_camera_to_ned = Eigen::Quaterniond(w[0], w[1], w[2], w[3]).normalized();
  // q_camera_to_ned = q_elev_to_ned ⊗ q_camera_to_elev, at the exposure; then turned on to now.
  return (q_camera_to_ned * config.q_camera_to_elev.conjugate() * delta).normalized();
}

mekf::Measurement<3, mekf::kAttitude> StarCameraReference::measure(const StarAttitude& s,
                                                                   const Eigen::Quaterniond& delta,
                                                                   const Eigen::Quaterniond& q_now,
                                                                   const StarCameraConfig& config) const {
  mekf::Measurement<3, mekf::kAttitude> m;
  // q_true = q̂ ⊗ δq(δθ): the residual is δθ itself, and H the identity on the attitude.
  m.residual = quat_log(q_now.conjugate() * measured_now(s, delta, config));
  m.h = Eigen::Matrix3d::Identity();
  // The camera's noise in its own frame, then in the elevation frame at the exposure, then now.
  const double a2 = config.alignment_sigma_rad * config.alignment_sigma_rad;
  const Eigen::Vector3d camera_var(s.sigma_roll_rad * s.sigma_roll_rad + a2,
                                   s.sigma_cross_rad * s.sigma_cross_rad + a2,
                                   s.sigma_cross_rad * s.sigma_cross_rad + a2);
  const Eigen::Matrix3d to_now =
      delta.toRotationMatrix().transpose() * config.q_camera_to_elev.toRotationMatrix();
  m.r = to_now * camera_var.asDiagonal() * to_now.transpose();
  m.gate = {mekf::Gate::Kind::mahalanobis, config.gate_sigma, 0.0, 1.0};
  m.limits = {mekf::GainLimits::Attitude::full, Eigen::Vector3d::UnitZ(), true};
  return m;
}

void StarCameraReference::applied(const Eigen::Vector3d& residual_rad, std::int64_t t_exposure_ns) {
  ++counters_.applied;
  last_applied_ns_ = std::max(last_applied_ns_, t_exposure_ns);
  counters_.last_residual_rad = residual_rad.norm();
  counters_.last_gated = false;
  consecutive_gated_ = 0;
}

bool StarCameraReference::gated(const Eigen::Vector3d& residual_rad, const Eigen::Matrix3d& r,
                                const StarCameraConfig& config) {
  ++counters_.gated;
  counters_.last_residual_rad = residual_rad.norm();
  counters_.last_gated = true;
  const double tolerance_rad =
      std::max(config.consistency_sigma * std::sqrt(2.0 * r.trace()), kConsistencyFloorRad);
  const bool agrees =
      consecutive_gated_ > 0 && (residual_rad - last_gated_residual_rad_).norm() < tolerance_rad;
  consecutive_gated_ = agrees ? consecutive_gated_ + 1 : 1;
  last_gated_residual_rad_ = residual_rad;
  if (consecutive_gated_ < config.reopen_after) return false;
  consecutive_gated_ = 0;
  return true;
}

}  // namespace pointing::estimate
