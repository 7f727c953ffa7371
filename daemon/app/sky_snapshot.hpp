#pragma once
// What the sky service (I/O thread, ~1 Hz) hands the RT loop through a Seqlock: the tracker after
// its full astrometry update (trivially copyable; the RT loop only propagates it), the UTC anchor
// for holdover, and the magnetic declination at the current position and date.
#include <cstdint>

#include "daemon/sky/time_source.hpp"
#include "daemon/sky/tracker.hpp"

namespace pointing::app {

struct SkySnapshot {
  bool target_valid = false;          // tracker holds an observable target
  sky::Tracker tracker{sky::Eop{}};
  std::int64_t utc_anchor_ns = 0;     // UTC at mono_anchor_ns (GPS, holdover, or system clock)
  std::int64_t mono_anchor_ns = 0;
  sky::UtcSource utc_source = sky::UtcSource::system_clock_fallback;
  bool declination_valid = false;
  double declination_rad = 0.0;       // WMM at the site and date (east positive)
  double field_ut = 0.0;              // WMM total intensity (calibration scoring)
  double inclination_deg = 0.0;
  char target_name[32] = "";
  std::int32_t plan_index = -1;       // -1: operator override or nothing
  bool stow = false;                  // the target is the stow position

  std::int64_t utc_at(std::int64_t t_mono_ns) const noexcept { return utc_anchor_ns + (t_mono_ns - mono_anchor_ns); }
};

}  // namespace pointing::app
