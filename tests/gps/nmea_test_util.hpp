#pragma once
// Helpers for the GPS tests: build checksummed sentences, feed text, collect reports.
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/gps/nmea_parser.hpp"

namespace pointing::drivers::gps::test {

// "$" + body + "*hh\r\n" with the correct checksum.
inline std::string sentence(std::string_view body) {
  char cs[8];
  std::snprintf(cs, sizeof cs, "*%02X\r\n", nmea_checksum(body));
  // Appended piecewise: GCC 12 -O3 raises a false -Wrestrict on "$" + std::string (PR 105329).
  std::string out;
  out.reserve(body.size() + 6);
  out.push_back('$');
  out.append(body);
  out.append(cs);
  return out;
}

inline std::vector<GpsFix> feed_all(NmeaParser& p, std::string_view bytes, std::int64_t t_ns = 1000) {
  std::vector<GpsFix> out;
  p.feed(bytes, t_ns, [&](const GpsFix& f) { out.push_back(f); });
  return out;
}

}  // namespace pointing::drivers::gps::test
