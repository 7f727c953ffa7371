#include "daemon/control/paper_pid.hpp"

#include <algorithm>

namespace pointing::control {

PaperPid::PaperPid(const PaperPidConfig& config) : cfg_(config) {}

void PaperPid::reset(double measurement, double output) {
  integral_ = std::clamp(output, cfg_.out_min, cfg_.out_max);
  last_measurement_ = measurement;
  initialised_ = true;
}

double PaperPid::step(double setpoint, double measurement, double dt_s) {
  if (!initialised_) {
    reset(measurement, measurement);
  }
  const double error = setpoint - measurement;
  integral_ = std::clamp(integral_ + cfg_.ki * dt_s * error, cfg_.out_min, cfg_.out_max);
  const double d_measurement = dt_s > 0.0 ? (measurement - last_measurement_) / dt_s : 0.0;
  last_measurement_ = measurement;
  return std::clamp(cfg_.kp * error + integral_ - cfg_.kd * d_measurement, cfg_.out_min, cfg_.out_max);
}

}  // namespace pointing::control
