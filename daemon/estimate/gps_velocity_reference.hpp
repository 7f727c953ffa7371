#pragma once
// The GPS receiver's horizontal velocity as a reference: the accelerometer read as what it is, a
// specific force.
//
// Two states, the horizontal velocity (NED), are propagated with R̂·f and corrected with the
// receiver's 1 Hz velocity. An attitude error δθ turns the sensed force, and the velocity drifts by
// −R̂·[f×]·δθ, so the tilt is observed through the velocity whatever the string does (the
// accelerometer's gravity reference cannot tell a steadily pushed pendulum's lean from tilt). The
// receiver's fix time is its report's arrival less a configured latency and the extra lag learned in
// flight (gps_latency_estimator.hpp); the estimate is compared at that time through a short history
// of the propagated integral.
#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "daemon/estimate/gps_latency_estimator.hpp"
#include "daemon/estimate/measurement.hpp"
#include "daemon/estimate/mekf_config.hpp"

namespace pointing::estimate {

class GpsVelocityReference {
 public:
  bool tracking() const { return tracking_; }
  // The first fix (or the first after an outage) starts the states; park() stops them.
  void start(std::int64_t t_fix_ns);
  void park();

  // One IMU step's velocity increment R̂·f·dt (north, east) at t_ns, for the history.
  void add_increment(const Eigen::Vector2d& dv_ne_mps, std::int64_t t_ns);
  // The best estimate of the velocity at t, given the estimate now.
  Eigen::Vector2d velocity_at(std::int64_t t_ns, const Eigen::Vector2d& velocity_now_ne_mps) const;
  // A receiver silent for long (above 18 km, SiRF StarIII) leaves nothing to aid.
  bool timed_out(std::int64_t t_ns, const MekfConfig& config) const;

  // The update for a fix: H = [0 … 0 I₂], R = σ²·I, a 5σ Mahalanobis gate that never refuses less
  // than MekfConfig::gps_velocity_gate_floor_mps.
  mekf::Measurement<2, mekf::kVelocity> measure(std::int64_t t_fix_ns, const Eigen::Vector2d& measured_ne_mps,
                                                const Eigen::Vector2d& velocity_now_ne_mps,
                                                const MekfConfig& config) const;
  // After the filter applied or gated a fix. rejected() is true when the rejections have run long
  // enough that the velocity, not the receiver, must be wrong (it ran off because the tilt did).
  // Each accepted fix after another one teaches the latency estimator.
  void accepted(std::int64_t t_fix_ns, const Eigen::Vector2d& measured_ne_mps, const MekfConfig& config);
  bool rejected(const MekfConfig& config);

  // How much later than configured the receiver's velocity is, as learned so far.
  double extra_latency_s() const { return 1e-9 * static_cast<double>(latency_.extra_lag_ns()); }

 private:
  void record(std::int64_t t_ns);
  // The integral at t, interpolated; false when t is before the history.
  bool integral_at(std::int64_t t_ns, Eigen::Vector2d& integral_ne_mps) const;
  void learn_latency(std::int64_t t_fix_ns, const Eigen::Vector2d& measured_ne_mps, const MekfConfig& config);
  std::int64_t epoch_ns(std::int64_t t_fix_ns) const { return t_fix_ns - latency_.extra_lag_ns(); }

  struct Point {
    std::int64_t t_ns = 0;
    Eigen::Vector2d integral_ne_mps = Eigen::Vector2d::Zero();
  };
  static constexpr std::int64_t kHistoryStepNs = 10'000'000;
  bool tracking_ = false;
  // The running integral of R̂·f (corrections never touch it), and its history over the last 3.2 s:
  // the largest candidate lag beyond the configured one (up to 2 s).
  Eigen::Vector2d propagated_ne_mps_ = Eigen::Vector2d::Zero();
  std::array<Point, 320> history_{};
  std::size_t history_next_ = 0;
  std::size_t history_count_ = 0;
  std::int64_t last_fix_ns_ = 0;
  int rejects_ = 0;
  GpsLatencyEstimator latency_;
};

}  // namespace pointing::estimate
