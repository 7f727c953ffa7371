#include "daemon/estimate/gps_velocity_reference.hpp"

#include <algorithm>

namespace pointing::estimate {

void GpsVelocityReference::start(std::int64_t t_fix_ns) {
  tracking_ = true;
  history_count_ = 0;
  latency_.forget_fixes();
  last_fix_ns_ = t_fix_ns;
  rejects_ = 0;
}

void GpsVelocityReference::park() {
  tracking_ = false;
  history_count_ = 0;
  latency_.forget_fixes();
}

void GpsVelocityReference::add_increment(const Eigen::Vector2d& dv_ne_mps, std::int64_t t_ns) {
  propagated_ne_mps_ += dv_ne_mps;
  record(t_ns);
}

void GpsVelocityReference::record(std::int64_t t_ns) {
  const std::size_t n = history_.size();
  if (history_count_ > 0) {
    const Point& last = history_[(history_next_ + n - 1) % n];
    if (t_ns - last.t_ns < kHistoryStepNs) return;
  }
  history_[history_next_] = Point{t_ns, propagated_ne_mps_};
  history_next_ = (history_next_ + 1) % n;
  history_count_ = std::min(history_count_ + 1, n);
}

bool GpsVelocityReference::integral_at(std::int64_t t_ns, Eigen::Vector2d& integral_ne_mps) const {
  // The history is in time order from its oldest point; a binary search finds the first point at or
  // after t.
  const std::size_t n = history_.size();
  auto point = [&](std::size_t j) -> const Point& {
    return history_[(history_next_ + n - history_count_ + j) % n];
  };
  if (history_count_ == 0 || t_ns >= point(history_count_ - 1).t_ns) {
    integral_ne_mps = propagated_ne_mps_;  // within one history step of now
    return true;
  }
  if (t_ns < point(0).t_ns) return false;
  std::size_t lo = 0, hi = history_count_ - 1;  // point(lo) <= t < point(hi)
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    (point(mid).t_ns <= t_ns ? lo : hi) = mid;
  }
  const Point& before = point(lo);
  const Point& after = point(hi);
  const double u = static_cast<double>(t_ns - before.t_ns) / static_cast<double>(after.t_ns - before.t_ns);
  integral_ne_mps = before.integral_ne_mps + u * (after.integral_ne_mps - before.integral_ne_mps);
  return true;
}

Eigen::Vector2d GpsVelocityReference::velocity_at(std::int64_t t_ns,
                                                  const Eigen::Vector2d& velocity_now_ne_mps) const {
  // The velocity now less what the accelerometer added since t (before the history: since its start).
  Eigen::Vector2d then = Eigen::Vector2d::Zero();
  if (!integral_at(t_ns, then)) {
    const std::size_t n = history_.size();
    then = history_[(history_next_ + n - history_count_) % n].integral_ne_mps;
  }
  return velocity_now_ne_mps - (propagated_ne_mps_ - then);
}

bool GpsVelocityReference::timed_out(std::int64_t t_ns, const MekfConfig& config) const {
  return t_ns - last_fix_ns_ > static_cast<std::int64_t>(config.gps_velocity_timeout_s * 1e9);
}

mekf::Measurement<2, mekf::kVelocity> GpsVelocityReference::measure(
    std::int64_t t_fix_ns, const Eigen::Vector2d& measured_ne_mps, const Eigen::Vector2d& velocity_now_ne_mps,
    const MekfConfig& config) const {
  mekf::Measurement<2, mekf::kVelocity> m;
  m.residual = measured_ne_mps - velocity_at(epoch_ns(t_fix_ns), velocity_now_ne_mps);
  m.h = Eigen::Matrix2d::Identity();
  m.r = Eigen::Matrix2d::Identity() * (config.gps_velocity_sigma_mps * config.gps_velocity_sigma_mps);
  m.gate = {mekf::Gate::Kind::mahalanobis, config.gps_velocity_gate_sigma, config.gps_velocity_gate_floor_mps,
            1.0};
  return m;
}

void GpsVelocityReference::accepted(std::int64_t t_fix_ns, const Eigen::Vector2d& measured_ne_mps,
                                    const MekfConfig& config) {
  rejects_ = 0;
  last_fix_ns_ = t_fix_ns;
  learn_latency(t_fix_ns, measured_ne_mps, config);
}

void GpsVelocityReference::learn_latency(std::int64_t t_fix_ns, const Eigen::Vector2d& measured_ne_mps,
                                         const MekfConfig& config) {
  GpsLatencyEstimator::LaggedIntegrals integrals;
  for (std::size_t i = 0; i < GpsLatencyEstimator::kLags; ++i) {
    // Too soon after a start for the largest lags: this fix cannot pair.
    if (!integral_at(t_fix_ns - GpsLatencyEstimator::lag_ns(i), integrals[i])) return;
  }
  latency_.add_fix(t_fix_ns, measured_ne_mps, integrals, config.gps_velocity_sigma_mps);
}

bool GpsVelocityReference::rejected(const MekfConfig& config) {
  return ++rejects_ >= config.gps_velocity_reinit_after_rejects;
}

}  // namespace pointing::estimate
