#pragma once
// Plays a GPS receiver: turns a world state (UTC, position, velocity) into the 1 Hz NMEA burst a
// SiRF StarIII sends (HARDWARE.md §8.1: GGA, GSA, GSV, RMC by default; VTG, ZDA optional; cycle
// starts with GGA and ends with RMC, ZDA before GGA), with valid checksums. Above the receiver's
// altitude limit (18 000 m, SiRF StarIII module datasheets, HARDWARE.md §8.1) it reports no fix
// like the real unit: GGA quality 0, GSA mode 1, RMC status V, position fields empty.
#include <cstdint>
#include <limits>
#include <string>

namespace pointing::fakes::gps {

struct FakeGpsState {
  std::int64_t utc_unix_ns = 0;
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_hae_m = 0.0;
  double geoid_sep_m = 0.0;  // geoid above the ellipsoid; GGA altitude is HAE - this (MSL)
  double speed_mps = 0.0;
  double track_deg = 0.0;
  bool fix = true;  // false: the receiver has no fix (no sky, cold start)
  int satellites_used = 8;
  double hdop = 0.9;
};

struct NmeaEmitterConfig {
  std::string talker = "GP";
  bool gsv = true;
  bool vtg = false;
  bool zda = false;
  // Fix is lost above this height (HAE). +inf disables the limit.
  double max_fix_height_m = 18'000.0;
};

class NmeaEmitter {
 public:
  explicit NmeaEmitter(NmeaEmitterConfig config = {}) : config_(std::move(config)) {}

  // One cycle's sentences, each "$...*hh\r\n".
  std::string burst(const FakeGpsState& state) const;

  // Whether `state` yields a fix (fix flag and the altitude limit).
  bool has_fix(const FakeGpsState& state) const;

  // "$" + body + "*hh\r\n".
  static std::string frame(const std::string& body);

 private:
  NmeaEmitterConfig config_;
};

}  // namespace pointing::fakes::gps
