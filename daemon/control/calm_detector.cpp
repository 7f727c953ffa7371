#include "daemon/control/calm_detector.hpp"

#include <algorithm>
#include <cmath>

namespace pointing::control {

bool CalmDetector::update(double base_az_rate_rps, double dt_s, double stage_az_rate_rps,
                          bool spikes_blanked) {
  if (!(dt_s > 0.0) || !std::isfinite(base_az_rate_rps)) {
    return calm_;
  }
  if (!std::isfinite(stage_az_rate_rps)) stage_az_rate_rps = 0.0;
  // Running mean until the averaging time is filled (a start in a spin must not read as calm),
  // then exponential.
  filled_s_ += dt_s;
  filtered_rps_ += std::min(1.0, dt_s / cfg_.lowpass_s) * (base_az_rate_rps - filtered_rps_);
  fast_filtered_rps_ += std::min(1.0, dt_s / cfg_.fast_lowpass_s) * (base_az_rate_rps - fast_filtered_rps_);
  stage_filtered_rps_ += std::min(1.0, dt_s / cfg_.lowpass_s) * (stage_az_rate_rps - stage_filtered_rps_);
  const double alpha = std::min(1.0, dt_s / std::min(filled_s_, cfg_.averaging_s));
  mean_square_ += alpha * (filtered_rps_ * filtered_rps_ - mean_square_);
  // What the gyro's scale tolerance can make of the stage's own turn is not base motion (config).
  const double rms = std::max(0.0, rms_rps() - cfg_.gyro_scale_tolerance * std::abs(stage_filtered_rps_));
  const bool spike = !spikes_blanked && (std::abs(fast_filtered_rps_) > cfg_.fast_spike_rps ||
                                         std::abs(filtered_rps_) > cfg_.spike_rps);
  if (spike || rms > cfg_.exit_rms_rps) {
    calm_ = false;
    below_s_ = 0.0;
  } else if (rms < cfg_.enter_rms_rps && filled_s_ >= cfg_.averaging_s) {
    below_s_ += dt_s;
    if (below_s_ >= cfg_.dwell_s) calm_ = true;
  } else if (!calm_) {
    below_s_ = 0.0;
  }
  return calm_;
}

double CalmDetector::rms_rps() const { return std::sqrt(std::max(0.0, mean_square_)); }

void CalmDetector::reset() {
  filtered_rps_ = 0.0;
  fast_filtered_rps_ = 0.0;
  stage_filtered_rps_ = 0.0;
  mean_square_ = 0.0;
  filled_s_ = 0.0;
  below_s_ = 0.0;
  calm_ = false;
}

}  // namespace pointing::control
