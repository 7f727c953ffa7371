#include "tests/eval/step_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pointing::eval {

StepMetrics step_metrics(std::span<const double> y, double dt_s, double step, double band) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  StepMetrics m;
  m.rise_s = nan;
  m.settling_s = nan;
  if (y.empty() || step == 0.0) {
    return m;
  }
  const double sign = step > 0.0 ? 1.0 : -1.0;
  double t10 = -1.0, t90 = -1.0, peak = 0.0, max_abs = 0.0;
  std::size_t last_outside = 0;
  bool ever_outside = false;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double v = sign * y[k] / (sign * step);
    if (t10 < 0.0 && v >= 0.1) t10 = static_cast<double>(k) * dt_s;
    if (t90 < 0.0 && v >= 0.9) t90 = static_cast<double>(k) * dt_s;
    peak = std::max(peak, v);
    max_abs = std::max(max_abs, std::abs(y[k]));
    if (!std::isfinite(y[k]) || std::abs(y[k] - step) > band * std::abs(step)) {
      last_outside = k;
      ever_outside = true;
    }
  }
  if (t10 >= 0.0 && t90 >= 0.0) m.rise_s = t90 - t10;
  m.peak = peak * step;
  m.overshoot_pct = std::max(0.0, (peak - 1.0) * 100.0);
  const std::size_t last_second = std::min(y.size(), static_cast<std::size_t>(std::lround(1.0 / dt_s)));
  double sum = 0.0;
  for (std::size_t k = y.size() - last_second; k < y.size(); ++k) sum += y[k];
  m.ss_error_rad = std::abs(step - sum / static_cast<double>(last_second));
  const bool settled_at_end = !ever_outside || last_outside + 1 < y.size();
  if (settled_at_end) {
    m.settling_s = ever_outside ? static_cast<double>(last_outside + 1) * dt_s : 0.0;
  }
  // Stable: bounded, finite, and settled with at least the final fifth of the record inside the band.
  m.stable = std::isfinite(max_abs) && max_abs < 10.0 * std::abs(step) && settled_at_end &&
             m.settling_s <= 0.8 * static_cast<double>(y.size()) * dt_s;
  if (!m.stable) {
    m.ss_error_rad = std::isfinite(m.ss_error_rad) ? m.ss_error_rad : nan;
  }
  return m;
}

}  // namespace pointing::eval
