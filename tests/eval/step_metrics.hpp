#pragma once
// Step-response figures as the paper's Table "clp_load" reports them: rise time 10–90 %, 2 % settling
// time, overshoot in % of the step, steady-state error, and whether the loop is stable at all.
#include <span>

namespace pointing::eval {

struct StepMetrics {
  double rise_s = 0.0;      // NaN if never reached 90 %
  double settling_s = 0.0;  // NaN if not inside the 2 % band at the end of the record
  double overshoot_pct = 0.0;
  double peak = 0.0;
  double ss_error_rad = 0.0;  // |step − mean over the last second|
  bool stable = false;        // bounded and settled inside the band by the end of the record
};

// y sampled every dt_s from t = 0 (the step instant) for a step of `step` from 0.
StepMetrics step_metrics(std::span<const double> y, double dt_s, double step, double band = 0.02);

}  // namespace pointing::eval
