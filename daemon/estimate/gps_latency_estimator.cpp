#include "daemon/estimate/gps_latency_estimator.hpp"

#include <algorithm>

namespace pointing::estimate {
namespace {

// About a minute of fixes at 1 Hz (four pairs each): long enough that the receiver's noise averages
// out over several swings, short enough to follow a change of the receiver's output.
constexpr double kForget = 1.0 - 1.0 / 240.0;
// Fewer pairs than this (ten fixes) cannot tell the lags apart through the receiver's noise.
constexpr std::size_t kMinPairs = 34;
// The best candidate takes over when its fit is better than the lag in use's by this many times the
// variance of one pair's difference (a likelihood ratio; that variance is estimated from the best
// fit itself, so a receiver noisier than configured asks for the same evidence).
constexpr double kSwitchChi2 = 4.0;
// One pair's squared difference counts at most this many (difference σ)²: a fix that passed the
// filter's gate but is still a glitch must not decide the lag alone.
constexpr double kClampSigmas2 = 16.0;

}  // namespace

void GpsLatencyEstimator::add_fix(std::int64_t t_fix_ns, const Eigen::Vector2d& receiver_ne_mps,
                                  const LaggedIntegrals& integrals, double receiver_sigma_mps) {
  const Fix fix{t_fix_ns, receiver_ne_mps, integrals};
  // A change of two fixes carries both fixes' noise.
  const double clamp = kClampSigmas2 * 2.0 * receiver_sigma_mps * receiver_sigma_mps;
  for (std::size_t j = 0; j < remembered_; ++j) {
    if (t_fix_ns - fixes_[j].t_ns <= kMaxPairSpanNs) add_pair(fix, fixes_[j], clamp);
  }
  for (std::size_t j = std::min(remembered_, fixes_.size() - 1); j > 0; --j) fixes_[j] = fixes_[j - 1];
  fixes_[0] = fix;
  remembered_ = std::min(remembered_ + 1, fixes_.size());
  choose();
}

void GpsLatencyEstimator::add_pair(const Fix& newer, const Fix& older, double clamp) {
  const Eigen::Vector2d receiver_change = newer.receiver_ne_mps - older.receiver_ne_mps;
  for (std::size_t i = 0; i < kLags; ++i) {
    const double d2 = (receiver_change - (newer.integrals[i] - older.integrals[i])).squaredNorm();
    cost_[i] = kForget * cost_[i] + std::min(d2, clamp);
  }
  weight_ = kForget * weight_ + 1.0;
  ++pairs_;
}

void GpsLatencyEstimator::choose() {
  if (pairs_ < kMinPairs) return;
  const auto best = static_cast<std::size_t>(std::min_element(cost_.begin(), cost_.end()) - cost_.begin());
  const double pair_variance = cost_[best] / weight_;
  if (cost_[current_] - cost_[best] > kSwitchChi2 * pair_variance) current_ = best;
}

}  // namespace pointing::estimate
