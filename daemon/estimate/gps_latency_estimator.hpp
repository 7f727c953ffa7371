#pragma once
// How late the receiver's velocity really is, learned in flight.
//
// A receiver reports each epoch's velocity after it: the burst's own transmission (≈ 0.6 s for a
// SiRF StarIII's GGA+RMC+GSA at 4800 baud) and its firmware's smoothing, which nobody on a payload
// team measures. Compared at the wrong time, a swinging gondola's velocity looks like a tilt error:
// at a 0.2 Hz swing of 0.3 m/s, half a second of lag is a 0.15 m/s residual, more than the
// receiver's own 0.1 m/s error.
//
// The change in the receiver's velocity between two accepted fixes (each fix against each of the
// last few, up to half a swing apart, where a lag shows most) is set against the change in the
// integral of R̂·f over the same interval, shifted back by each candidate lag. That integral is
// never corrected by the filter, so the comparison does not see the filter's own velocity state
// (which the chosen lag has already shaped), and a constant tilt error adds the same term at every
// lag. Each candidate keeps an exponentially forgotten sum of squared differences; the lag in use
// moves to the best candidate only when it fits significantly better, so a still payload (where every
// lag fits alike, and the lag does not matter) keeps the one it has.
#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

namespace pointing::estimate {

class GpsLatencyEstimator {
 public:
  // Candidate lags beyond the epoch the receiver was configured to have, in kLagStepNs steps.
  static constexpr std::int64_t kLagStepNs = 50'000'000;
  static constexpr std::int64_t kMinLagNs = -200'000'000;
  static constexpr std::size_t kLags = 29;  // −0.2 … +1.2 s

  static constexpr std::int64_t lag_ns(std::size_t i) {
    return kMinLagNs + static_cast<std::int64_t>(i) * kLagStepNs;
  }

  // The integral of R̂·f at a fix's configured epoch less lag_ns(i), for every candidate i.
  using LaggedIntegrals = std::array<Eigen::Vector2d, kLags>;

  // An accepted fix: its configured epoch, the receiver's velocity and the lagged integrals. It is
  // paired with each remembered fix at most kMaxPairSpanNs older.
  void add_fix(std::int64_t t_fix_ns, const Eigen::Vector2d& receiver_ne_mps,
               const LaggedIntegrals& integrals, double receiver_sigma_mps);
  // The integral restarts with the velocity states after an outage: older fixes no longer pair.
  void forget_fixes() { remembered_ = 0; }

  // The extra lag in use (0 until enough pairs say otherwise).
  std::int64_t extra_lag_ns() const { return lag_ns(current_); }

 private:
  static constexpr std::int64_t kMaxPairSpanNs = 4'500'000'000;
  struct Fix {
    std::int64_t t_ns = 0;
    Eigen::Vector2d receiver_ne_mps = Eigen::Vector2d::Zero();
    LaggedIntegrals integrals{};
  };
  void add_pair(const Fix& newer, const Fix& older, double clamp);
  void choose();

  std::array<Fix, 4> fixes_{};  // the last accepted fixes, newest at fixes_[0]
  std::size_t remembered_ = 0;
  std::array<double, kLags> cost_{};
  double weight_ = 0.0;  // the forgotten count of pairs behind each cost
  std::size_t current_ = static_cast<std::size_t>(-kMinLagNs / kLagStepNs);  // the configured epoch
  std::size_t pairs_ = 0;
};

}  // namespace pointing::estimate
