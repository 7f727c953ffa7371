#include "daemon/control/axis_controller.hpp"

#include <algorithm>
#include <cmath>

namespace pointing::control {

AzAxisController::AzAxisController(const AzAxisConfig& config)
    : cfg_(config), rate_pid_(config.rate_pid), pwm_pid_(config.pwm_pid) {}

void AzAxisController::reset(double meas_rad) {
  rate_pid_.reset(meas_rad, meas_rad, 0.0);
  pwm_pid_.reset(meas_rad, meas_rad, 0.0);
  lead_rate_rps_ = 0.0;
}

AzAxisOutput AzAxisController::step(const AzAxisInput& in, double dt_s) {
  AzAxisOutput out;
  out.drive = cfg_.drive;
  const double ff_rate = cfg_.feedforward ? in.ref_rate_rps : 0.0;
  switch (cfg_.drive) {
    case AzDrive::velocity: {
      const double rate = rate_pid_.step(in.ref_rad + ff_rate * in.delay_s, in.meas_rad, dt_s, ff_rate);
      out.joint_rate_rps = std::clamp(rate, -cfg_.max_rate_rps, cfg_.max_rate_rps);
      out.joint_rad = in.ref_rad;
      break;
    }
    case AzDrive::position: {
      const double tau_s = in.calm ? cfg_.calm_lead_rate_lowpass_s : cfg_.lead_rate_lowpass_s;
      lead_rate_rps_ += (tau_s > dt_s ? dt_s / tau_s : 1.0) * (ff_rate - lead_rate_rps_);
      const double lead_s =
          in.calm && cfg_.calm_position_lead_s > 0.0 ? cfg_.calm_position_lead_s : cfg_.position_lead_s;
      out.joint_rad = in.ref_rad + lead_rate_rps_ * (lead_s + in.delay_s);
      out.joint_rate_rps = ff_rate;
      break;
    }
    case AzDrive::pwm: {
      const double volts = pwm_pid_.step(in.ref_rad + ff_rate * in.delay_s, in.meas_rad, dt_s,
                                         ff_rate * cfg_.back_emf_v_per_rps);
      out.pwm_duty = std::clamp(volts / cfg_.supply_v, -1.0, 1.0);
      out.joint_rad = in.ref_rad;
      break;
    }
  }
  return out;
}

ElAxisController::ElAxisController(const ElAxisConfig& config) : cfg_(config) {}

void ElAxisController::reset(double joint_rad) {
  last_cmd_rad_ = std::clamp(joint_rad, cfg_.min_rad, cfg_.max_rad);
  trim_rad_ = 0.0;
}

double ElAxisController::step(double ref_rad, double ref_rate_rps, double pointing_error_rad, double dt_s) {
  trim_rad_ = std::clamp(trim_rad_ + cfg_.trim_ki_per_s * pointing_error_rad * dt_s, -cfg_.trim_limit_rad,
                         cfg_.trim_limit_rad);
  double cmd = ref_rad + ref_rate_rps * cfg_.lead_s + trim_rad_;
  cmd = std::clamp(cmd, cfg_.min_rad, cfg_.max_rad);
  const double max_step = cfg_.max_rate_rps * dt_s;
  cmd = std::clamp(cmd, last_cmd_rad_ - max_step, last_cmd_rad_ + max_step);
  last_cmd_rad_ = cmd;
  return cmd;
}

double ElServoPredictor::step(double command_rad, double dt_s) {
  const double error = command_rad - joint_rad_;
  const double rate = std::clamp(error / cfg_.time_constant_s, -cfg_.max_rate_rps, cfg_.max_rate_rps);
  const double step = rate * dt_s;
  joint_rad_ += std::abs(step) > std::abs(error) ? error : step;
  return joint_rad_;
}

}  // namespace pointing::control
