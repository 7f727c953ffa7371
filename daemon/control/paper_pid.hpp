#pragma once
// The paper's hardware PID as a baseline (arXiv:1609.00184 §"Hardware implementation": Kp = 2, Ki = 1,
// Kd = 2 on the Arduino Uno). The paper shows only a block diagram, so this is our reading of what an
// Arduino sketch of the time did with the standard Arduino PID library (PID_v1 behaviour, described,
// not copied): input = the measured angle, setpoint = the target angle, output = the servo's goal
// angle; proportional on error, derivative on measurement (no kick), integral accumulated with the
// sample time and clamped to the output limits, output clamped to the same limits; started
// bumplessly with the integral = the current output. No tilt correction, no feed-forward.
// Because P and I act on an angle and produce an angle, the gains are dimensionless (Kp), 1/s (Ki) and
// s (Kd) and do not depend on degrees vs radians.
#include <limits>

namespace pointing::control {

struct PaperPidConfig {
  double kp = 2.0;  // paper: hardware gains Kp = 2, Ki = 1, Kd = 2
  double ki = 1.0;
  double kd = 2.0;
  double out_min = -std::numeric_limits<double>::infinity();
  double out_max = std::numeric_limits<double>::infinity();
};

class PaperPid {
 public:
  explicit PaperPid(const PaperPidConfig& config = {});
  void reset(double measurement, double output);
  double step(double setpoint, double measurement, double dt_s);
  const PaperPidConfig& config() const { return cfg_; }

 private:
  PaperPidConfig cfg_;
  double integral_ = 0.0;
  double last_measurement_ = 0.0;
  bool initialised_ = false;
};

}  // namespace pointing::control
