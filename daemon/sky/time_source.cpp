#include "daemon/sky/time_source.hpp"

namespace pointing::sky {

const char* to_string(UtcSource s) noexcept {
  switch (s) {
    case UtcSource::gps:
      return "gps";
    case UtcSource::holdover:
      return "holdover";
    case UtcSource::system_clock_fallback:
      return "system_clock_fallback";
  }
  return "unknown";
}

void TimeSource::on_gps_utc(std::int64_t utc_ns, std::int64_t t_mono_ns) noexcept {
  if (have_gps_ && t_mono_ns < gps_mono_ns_) return;
  have_gps_ = true;
  gps_utc_ns_ = utc_ns;
  gps_mono_ns_ = t_mono_ns;
}

UtcEstimate TimeSource::utc_at(std::int64_t t_mono_ns, std::int64_t system_utc_ns) const noexcept {
  if (!have_gps_) return {system_utc_ns, UtcSource::system_clock_fallback, 0.0};
  const std::int64_t dt_ns = t_mono_ns - gps_mono_ns_;
  const double age_s = static_cast<double>(dt_ns) * 1e-9;
  const UtcSource src = (age_s <= cfg_.gps_fresh_s) ? UtcSource::gps : UtcSource::holdover;
  return {gps_utc_ns_ + dt_ns, src, age_s};
}

}  // namespace pointing::sky
