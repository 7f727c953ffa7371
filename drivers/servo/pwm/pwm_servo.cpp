#include "drivers/servo/pwm/pwm_servo.hpp"

#include <algorithm>
#include <cmath>

namespace pointing::drivers::pwm {

double joint_deg_to_pulse_us(const PwmServoCalibration& cal, double joint_deg) noexcept {
  const auto& t = cal.table;
  if (t.size() >= 2) {
    // Piecewise linear; outside the table, extend the end segments.
    std::size_t i = 1;
    while (i + 1 < t.size() && joint_deg > t[i].first) {
      ++i;
    }
    const auto& [a0, p0] = t[i - 1];
    const auto& [a1, p1] = t[i];
    return p0 + (joint_deg - a0) * (p1 - p0) / (a1 - a0);
  }
  return cal.pulse_at_0deg_us + joint_deg * (cal.pulse_at_90deg_us - cal.pulse_at_0deg_us) / 90.0;
}

Result<PwmServo, std::string> PwmServo::open(const PwmServoConfig& c) {
  const auto& t = c.calibration.table;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i].first > t[i - 1].first)) {
      return Unexpected{std::string("PWM servo calibration table must be strictly increasing in angle")};
    }
  }
  if (t.size() == 1) {
    return Unexpected{std::string("PWM servo calibration table needs at least two points")};
  }
  if (!(c.min_joint_deg < c.max_joint_deg) || !(c.min_pulse_us < c.max_pulse_us) || c.min_pulse_us <= 0.0) {
    return Unexpected{std::string("PWM servo limits: need min < max and pulses > 0")};
  }
  if (c.max_pulse_us * 1000.0 > static_cast<double>(c.pwm.period_ns)) {
    return Unexpected{"PWM servo: max pulse " + std::to_string(c.max_pulse_us) +
                      " us does not fit the period " + std::to_string(c.pwm.period_ns) + " ns"};
  }
  auto pwm = SysfsPwm::open(c.pwm);
  if (!pwm) {
    return Unexpected{pwm.error()};
  }
  return PwmServo(c, std::move(*pwm));
}

Result<void, PwmError> PwmServo::command(const ElServoCommand& cmd) noexcept {
  ++counters_.commands;
  if (!cmd.enable) {
    return disable();
  }
  double deg = std::isfinite(cmd.joint_deg) ? cmd.joint_deg : config_.min_joint_deg;
  if (deg < config_.min_joint_deg || deg > config_.max_joint_deg || !std::isfinite(cmd.joint_deg)) {
    ++counters_.angle_clamped;
    deg = std::clamp(deg, config_.min_joint_deg, config_.max_joint_deg);
  }
  double pulse_us = joint_deg_to_pulse_us(config_.calibration, deg);
  if (pulse_us < config_.min_pulse_us || pulse_us > config_.max_pulse_us) {
    ++counters_.pulse_clamped;
    pulse_us = std::clamp(pulse_us, config_.min_pulse_us, config_.max_pulse_us);
  }
  const auto duty_ns = static_cast<std::int64_t>(std::llround(pulse_us * 1000.0));
  if (auto r = pwm_.set_duty_ns(duty_ns); !r) {
    ++counters_.write_errors;
    return r;
  }
  last_joint_deg_ = deg;
  if (!pwm_.enabled()) {
    if (auto r = pwm_.set_enabled(true); !r) {
      ++counters_.write_errors;
      return r;
    }
  }
  return {};
}

Result<void, PwmError> PwmServo::disable() noexcept {
  auto r = pwm_.set_enabled(false);
  if (!r) {
    ++counters_.write_errors;
  }
  return r;
}

}  // namespace pointing::drivers::pwm
