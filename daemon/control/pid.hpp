#pragma once
// Discrete 2-DOF PID (Åström & Hägglund's ISA form with setpoint weights):
//   u = Kp(β r − y) + Ki ∫(r − y) dt + Kd · s/(Tf s + 1) · (γ r − y) + u_ff
// γ = 0 puts the derivative on the measurement (no kick on setpoint steps); β < 1 softens the
// proportional kick. The derivative filter is backward Euler (stable for any Tf ≥ 0), the integral
// forward Euler. Saturation: output limits, then a slew limit on the output; anti-windup by clamping
// (conditional integration) or back-calculation. No allocation, no I/O: one call per loop tick.
#include <limits>

namespace pointing::control {

enum class AntiWindup : unsigned char { none = 0, clamp = 1, back_calculation = 2 };

struct PidConfig {
  double kp = 0.0;
  double ki = 0.0;                   // per second
  double kd = 0.0;                   // seconds
  double setpoint_weight_p = 1.0;    // β
  double setpoint_weight_d = 0.0;    // γ (0: derivative on measurement)
  double derivative_filter_s = 0.0;  // Tf; 0 = unfiltered backward difference
  double out_min = -std::numeric_limits<double>::infinity();
  double out_max = std::numeric_limits<double>::infinity();
  double slew_per_s = std::numeric_limits<double>::infinity();
  AntiWindup anti_windup = AntiWindup::clamp;
  double tracking_time_s = 0.1;  // Tt for back-calculation
};

class Pid {
 public:
  explicit Pid(const PidConfig& config = {});

  // Bumpless start: the next output continues from `output` with no derivative kick.
  void reset(double setpoint, double measurement, double output = 0.0);
  double step(double setpoint, double measurement, double dt_s, double feedforward = 0.0);

  double integral() const { return integral_; }
  double last_output() const { return output_; }
  bool saturated() const { return saturated_; }
  const PidConfig& config() const { return cfg_; }
  void set_config(const PidConfig& config) { cfg_ = config; }

 private:
  PidConfig cfg_;
  double integral_ = 0.0;
  double derivative_ = 0.0;
  double previous_d_input_ = 0.0;
  double output_ = 0.0;
  bool initialised_ = false;
  bool saturated_ = false;
};

}  // namespace pointing::control
