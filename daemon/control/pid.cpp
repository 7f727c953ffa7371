#include "daemon/control/pid.hpp"

#include <algorithm>
#include <cmath>

namespace pointing::control {

Pid::Pid(const PidConfig& config) : cfg_(config) {}

void Pid::reset(double setpoint, double measurement, double output) {
  derivative_ = 0.0;
  previous_d_input_ = cfg_.setpoint_weight_d * setpoint - measurement;
  // Choose the integral so that the P term plus it reproduces the current output.
  integral_ = output - cfg_.kp * (cfg_.setpoint_weight_p * setpoint - measurement);
  output_ = output;
  initialised_ = true;
  saturated_ = false;
}

double Pid::step(double setpoint, double measurement, double dt_s, double feedforward) {
  if (!initialised_) {
    reset(setpoint, measurement, 0.0);
    integral_ = 0.0;
  }
  const double error = setpoint - measurement;
  const double p = cfg_.kp * (cfg_.setpoint_weight_p * setpoint - measurement);

  const double d_input = cfg_.setpoint_weight_d * setpoint - measurement;
  if (dt_s > 0.0) {
    const double tf = cfg_.derivative_filter_s;
    derivative_ = (tf * derivative_ + cfg_.kd * (d_input - previous_d_input_)) / (tf + dt_s);
  }
  previous_d_input_ = d_input;

  const double candidate_integral = integral_ + cfg_.ki * error * dt_s;
  const double unsaturated = p + candidate_integral + derivative_ + feedforward;
  double out = std::clamp(unsaturated, cfg_.out_min, cfg_.out_max);
  if (std::isfinite(cfg_.slew_per_s) && dt_s > 0.0) {
    const double max_step = cfg_.slew_per_s * dt_s;
    out = std::clamp(out, output_ - max_step, output_ + max_step);
  }
  saturated_ = out != unsaturated;

  switch (cfg_.anti_windup) {
    case AntiWindup::none:
      integral_ = candidate_integral;
      break;
    case AntiWindup::clamp:
      // Conditional integration: do not integrate further into the saturation.
      if (!saturated_ || (unsaturated > out && error < 0.0) || (unsaturated < out && error > 0.0)) {
        integral_ = candidate_integral;
      }
      break;
    case AntiWindup::back_calculation:
      integral_ = candidate_integral + (out - unsaturated) * dt_s / std::max(cfg_.tracking_time_s, dt_s);
      break;
  }
  output_ = out;
  return out;
}

}  // namespace pointing::control
