#include "daemon/estimate/tkj_kalman.hpp"

namespace pointing::estimate {

double TkjKalman::update(double accel_angle_deg, double gyro_rate_dps, double dt_s) {
  // Predict: angle += dt·(rate − bias); P = F P Fᵀ + Q with F = [[1, −dt], [0, 1]] and the TKJ
  // per-step Q = diag(Q_angle, Q_bias)·dt.
  const double rate_dps = gyro_rate_dps - bias_dps_;
  angle_deg_ += dt_s * rate_dps;
  p_[0][0] += dt_s * (dt_s * p_[1][1] - p_[0][1] - p_[1][0] + config_.q_angle);
  p_[0][1] -= dt_s * p_[1][1];
  p_[1][0] -= dt_s * p_[1][1];
  p_[1][1] += config_.q_bias * dt_s;

  // Update with the accelerometer angle, H = [1, 0].
  const double s = p_[0][0] + config_.r_measure;
  const double k0 = p_[0][0] / s;
  const double k1 = p_[1][0] / s;
  const double y = accel_angle_deg - angle_deg_;
  angle_deg_ += k0 * y;
  bias_dps_ += k1 * y;
  const double p00 = p_[0][0];
  const double p01 = p_[0][1];
  p_[0][0] -= k0 * p00;
  p_[0][1] -= k0 * p01;
  p_[1][0] -= k1 * p00;
  p_[1][1] -= k1 * p01;
  return angle_deg_;
}

}  // namespace pointing::estimate
