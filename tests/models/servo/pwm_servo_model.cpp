#include "tests/models/servo/pwm_servo_model.hpp"

#include <algorithm>
#include <cmath>

namespace pointing::models {

PwmServoModel::PwmServoModel(const PwmServoParams& params)
    : p_(params),
      substeps_per_frame_(
          std::max(1, static_cast<int>(std::lround(params.frame_period_s / params.substep_s)))) {
  reset(p_.min_joint_deg);
}

void PwmServoModel::reset(double joint_deg) {
  joint_deg_ = std::clamp(joint_deg, p_.min_joint_deg, p_.max_joint_deg);
  rate_dps_ = 0.0;
  commanded_deg_ = joint_deg_;
  target_deg_ = joint_deg_;
  commanded_enable_ = true;
  enabled_ = true;
  substep_counter_ = 0;
  pending_s_ = 0.0;
}

void PwmServoModel::set_command(double joint_deg, bool enable) {
  commanded_deg_ = joint_deg;
  commanded_enable_ = enable;
}

void PwmServoModel::substep() {
  if (substep_counter_ == 0) {
    // A new frame: the servo measures the pulse. The mechanical end stops clamp the target.
    target_deg_ = std::clamp(commanded_deg_, p_.min_joint_deg, p_.max_joint_deg);
    enabled_ = commanded_enable_;
  }
  substep_counter_ = (substep_counter_ + 1) % substeps_per_frame_;
  const double error = target_deg_ - joint_deg_;
  if (!enabled_ || std::abs(error) <= 0.5 * p_.dead_band_deg) {
    rate_dps_ = 0.0;  // inside the dead band the servo does not drive (and unpowered it just holds)
    return;
  }
  rate_dps_ = std::clamp(error / p_.time_constant_s, -p_.max_rate_dps, p_.max_rate_dps);
  const double step = rate_dps_ * p_.substep_s;
  joint_deg_ += std::abs(step) > std::abs(error) ? error : step;
}

void PwmServoModel::advance(double duration_s) {
  pending_s_ += duration_s;
  const double eps = 1e-9 * p_.substep_s;
  while (pending_s_ >= p_.substep_s - eps) {
    substep();
    pending_s_ -= p_.substep_s;
  }
}

}  // namespace pointing::models
