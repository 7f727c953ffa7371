#pragma once
// A star camera's attitude solution as a reference: an absolute attitude of the camera, so of the
// elevation frame it rides (through the camera's alignment to the boresight), that bounds heading,
// tilt and, through them, the gyro biases.
//
// A solution is valid at its exposure, which is up to a few seconds older than the filter's state
// when it arrives. The filter's gyro-propagated attitude increments (corrections never touch them)
// are kept in a short ring; the solution is carried forward to now by the increment since its
// exposure, and the residual formed against the state now: δθ = log(q̂⁻¹ ⊗ q_meas ⊗ Δq). Its noise
// is the camera's own (across the boresight and about it) plus its alignment's uncertainty, turned
// by Δq likewise. A lost-in-space mismatch (a confident, wrong solution) is refused by a Mahalanobis
// gate on the prediction; a run of refused solutions that agree with each other means the filter,
// not the camera, is wrong, and the attitude is reopened to take them.
#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Geometry>

#include "daemon/common/angles.hpp"
#include "daemon/estimate/measurement.hpp"

namespace pointing::estimate {

// One solution in the local frame, as the app hands it to the RT thread (trivially copyable).
struct StarAttitude {
  std::int64_t t_exposure_mono_ns = 0;
  std::array<double, 4> q_camera_to_ned_wxyz{1.0, 0.0, 0.0, 0.0};
  double sigma_cross_rad = 0.0;  // 1σ per axis across the boresight
  double sigma_roll_rad = 0.0;   // 1σ about the boresight
};

struct StarCameraConfig {
  // The camera's frame (+x its optical axis, +z its image down) in the elevation frame, as surveyed
  // on the ground, and the 1σ of that survey per axis (1′: a survey against the instrument on a
  // star field, a few of the camera's ~28″ pixels).
  Eigen::Quaterniond q_camera_to_elev = Eigen::Quaterniond::Identity();
  double alignment_sigma_rad = 60.0 * kArcsecToDeg * kDegToRad;
  // Mahalanobis gate (3 degrees of freedom): 4σ refuses a consistent solution once in ~900
  // (χ²₃ > 16: p = 0.0011), and a lost-in-space mismatch, typically degrees off, every time.
  double gate_sigma = 4.0;
  // This many refused solutions in a row that agree with each other to within
  // consistency_sigma × their combined noise: the filter's attitude is reopened.
  int reopen_after = 3;
  double consistency_sigma = 5.0;
  // For this long after a solution the magnetometer and the gravity reference rest: the sky holds
  // the heading and the tilt, and the gyro carries them between solutions far better than a compass
  // with an anomaly or an accelerometer with a mounting error does.
  double holdoff_s = 10.0;
};

// What became of one solution; `unsupported` is an estimator that takes no star camera (the paper's).
enum class StarUpdate : std::uint8_t {
  applied,
  gated,
  reopened,
  too_old,
  not_initialised,
  bad_input,
  unsupported
};

// The outcome as telemetry's star_solution event names it: applied, gated, reopened, too_old or
// not_used (the estimator could not use it).
constexpr const char* to_string(StarUpdate u) {
  switch (u) {
    case StarUpdate::applied:
      return "applied";
    case StarUpdate::gated:
      return "gated";
    case StarUpdate::reopened:
      return "reopened";
    case StarUpdate::too_old:
      return "too_old";
    case StarUpdate::not_initialised:
    case StarUpdate::bad_input:
    case StarUpdate::unsupported:
      break;
  }
  return "not_used";
}

struct StarCameraCounters {
  std::uint32_t applied = 0;
  std::uint32_t gated = 0;  // refused by the gate (a reopen's own solutions included)
  std::uint32_t reopened = 0;
  std::uint32_t too_old = 0;       // the exposure was older than the increment ring (or in the future)
  double last_residual_rad = 0.0;  // |residual| of the last solution, applied or not
  bool last_gated = false;
};

class StarCameraReference {
 public:
  // The ring spans at least kHistoryCapacity × kHistoryStepNs (5.1 s): a solution older than that
  // cannot be placed and is dropped.
  static constexpr std::size_t kHistoryCapacity = 1024;
  static constexpr std::int64_t kHistoryStepNs = 5'000'000;

  // One propagation step's attitude increment (body frame, q ← q ⊗ dq) ending at t_ns.
  void add_increment(const Eigen::Quaterniond& dq, std::int64_t t_ns);
  // The gyro-propagated turn from t_ns to the newest increment (q_now = q_then ⊗ Δ); false when t_ns
  // is outside the ring.
  bool increment_since(std::int64_t t_ns, Eigen::Quaterniond& delta) const;

  // The elevation frame's attitude the solution measures, carried to now by delta.
  Eigen::Quaterniond measured_now(const StarAttitude& s, const Eigen::Quaterniond& delta,
                                  const StarCameraConfig& config) const;
  // The update: residual log(q̂⁻¹ ⊗ q_meas_now), H = [I₃ 0 …], R from the camera and its alignment.
  mekf::Measurement<3, mekf::kAttitude> measure(const StarAttitude& s, const Eigen::Quaterniond& delta,
                                                const Eigen::Quaterniond& q_now,
                                                const StarCameraConfig& config) const;

  // After the filter applied or gated a solution. gated() is true when the refusals have run long
  // and consistently enough that the filter must reopen its attitude.
  void applied(const Eigen::Vector3d& residual_rad, std::int64_t t_exposure_ns);
  // The camera holds the attitude: a solution (applied or gated) came within config.holdoff_s
  // before t_ns, and one was applied within kHoldWithoutApplied x holdoff_s. A gated one counts: the
  // camera is alive, and a filter the compass pulled away from it is what the reopen rule corrects.
  // But a camera whose every solution is refused (lost in space each time, never agreeing) gives
  // the compass and the gravity reference back, rather than leave the gyro alone.
  bool holds_attitude(std::int64_t t_ns, const StarCameraConfig& config) const {
    const double holdoff_ns = config.holdoff_s * 1e9;
    return counters_.applied > 0 && static_cast<double>(t_ns - last_seen_ns_) < holdoff_ns &&
           static_cast<double>(t_ns - last_applied_ns_) < kHoldWithoutApplied * holdoff_ns;
  }
  static constexpr double kHoldWithoutApplied = 3.0;
  void seen(std::int64_t t_exposure_ns) { last_seen_ns_ = std::max(last_seen_ns_, t_exposure_ns); }
  bool gated(const Eigen::Vector3d& residual_rad, const Eigen::Matrix3d& r, const StarCameraConfig& config);
  void reopened() { ++counters_.reopened; }
  void too_old() { ++counters_.too_old; }
  const StarCameraCounters& counters() const { return counters_; }

 private:
  struct Point {
    std::int64_t t_ns = 0;
    Eigen::Quaterniond integral = Eigen::Quaterniond::Identity();
  };
  // The running product of the increments (never corrected) and its history.
  Eigen::Quaterniond integral_ = Eigen::Quaterniond::Identity();
  std::int64_t newest_ns_ = 0;
  std::array<Point, kHistoryCapacity> history_{};
  std::size_t history_next_ = 0;
  std::size_t history_count_ = 0;

  StarCameraCounters counters_;
  int consecutive_gated_ = 0;
  std::int64_t last_seen_ns_ = 0;
  std::int64_t last_applied_ns_ = 0;
  Eigen::Vector3d last_gated_residual_rad_ = Eigen::Vector3d::Zero();
};

}  // namespace pointing::estimate
