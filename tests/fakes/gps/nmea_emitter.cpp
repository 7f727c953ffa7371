#include "tests/fakes/gps/nmea_emitter.hpp"

#include <cmath>
#include <cstdio>

namespace pointing::fakes::gps {
namespace {

constexpr std::int64_t kNsPerDay = 86'400'000'000'000LL;
constexpr double kKnotPerMps = 3600.0 / 1852.0;

struct Civil {
  int year, month, day, hh, mm, ss, ms;
};

// POSIX ns -> civil UTC (days-to-civil over 400-year eras).
Civil to_civil(std::int64_t utc_ns) {
  std::int64_t days = utc_ns / kNsPerDay;
  std::int64_t tod_ns = utc_ns % kNsPerDay;
  if (tod_ns < 0) {
    tod_ns += kNsPerDay;
    --days;
  }
  const std::int64_t z = days + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  Civil c{};
  c.day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  c.month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  c.year = static_cast<int>(yoe + era * 400 + (c.month <= 2 ? 1 : 0));
  const std::int64_t ms = tod_ns / 1'000'000;
  c.hh = static_cast<int>(ms / 3'600'000);
  c.mm = static_cast<int>(ms / 60'000 % 60);
  c.ss = static_cast<int>(ms / 1000 % 60);
  c.ms = static_cast<int>(ms % 1000);
  return c;
}

// "ddmm.mmmm,N" / "dddmm.mmmm,E" (SiRF prints 4 decimals of a minute, ~0.2 m).
std::string lat_lon(double deg, bool is_lat) {
  const double a = std::abs(deg);
  int d = static_cast<int>(a);
  double m = (a - d) * 60.0;
  if (std::round(m * 1e4) >= 600000.0) {  // 59.99995' rounds up to the next degree
    ++d;
    m = 0.0;
  }
  char buf[32];
  if (is_lat) {
    std::snprintf(buf, sizeof buf, "%02d%07.4f,%c", d, m, deg < 0 ? 'S' : 'N');
  } else {
    std::snprintf(buf, sizeof buf, "%03d%07.4f,%c", d, m, deg < 0 ? 'W' : 'E');
  }
  return buf;
}

}  // namespace

std::string NmeaEmitter::frame(const std::string& body) {
  unsigned sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char cs[8];
  std::snprintf(cs, sizeof cs, "*%02X\r\n", sum & 0xffU);
  std::string out;  // piecewise: GCC 12 -O3 raises a false -Wrestrict on "$" + std::string
  out.reserve(body.size() + 6);
  out.push_back('$');
  out.append(body);
  out.append(cs);
  return out;
}

bool NmeaEmitter::has_fix(const FakeGpsState& s) const {
  return s.fix && s.height_hae_m <= config_.max_fix_height_m;
}

std::string NmeaEmitter::burst(const FakeGpsState& s) const {
  const Civil c = to_civil(s.utc_unix_ns);
  const bool fix = has_fix(s);
  const std::string& t = config_.talker;
  char time[48];
  std::snprintf(time, sizeof time, "%02d%02d%02d.%03d", c.hh, c.mm, c.ss, c.ms);
  char buf[320];
  std::string out;
  if (config_.zda) {
    std::snprintf(buf, sizeof buf, "%sZDA,%s,%02d,%02d,%04d,,", t.c_str(), time, c.day, c.month, c.year);
    out += frame(buf);
  }
  if (fix) {
    std::snprintf(buf, sizeof buf, "%sGGA,%s,%s,%s,1,%02d,%.1f,%.1f,M,%.1f,M,,0000", t.c_str(), time,
                  lat_lon(s.lat_deg, true).c_str(), lat_lon(s.lon_deg, false).c_str(), s.satellites_used,
                  s.hdop, s.height_hae_m - s.geoid_sep_m, s.geoid_sep_m);
    out += frame(buf);
    std::snprintf(buf, sizeof buf, "%sGSA,A,3,01,02,03,04,05,06,07,08,,,,,%.1f,%.1f,%.1f", t.c_str(),
                  s.hdop * 1.5, s.hdop, s.hdop * 1.2);
    out += frame(buf);
  } else {
    std::snprintf(buf, sizeof buf, "%sGGA,%s,,,,,0,00,,,M,,M,,0000", t.c_str(), time);
    out += frame(buf);
    out += frame(t + "GSA,A,1,,,,,,,,,,,,,,,");
  }
  if (config_.gsv) {
    out += frame(t + "GSV,2,1,08,01,45,030,40,02,30,090,38,03,60,150,42,04,15,210,33");
    out += frame(t + "GSV,2,2,08,05,70,270,45,06,20,330,30,07,10,000,28,08,50,180,41");
  }
  char date[24];
  std::snprintf(date, sizeof date, "%02d%02d%02d", c.day, c.month, c.year % 100);
  if (fix) {
    std::snprintf(buf, sizeof buf, "%sRMC,%s,A,%s,%s,%.2f,%.2f,%s,,", t.c_str(), time,
                  lat_lon(s.lat_deg, true).c_str(), lat_lon(s.lon_deg, false).c_str(),
                  s.speed_mps * kKnotPerMps, s.track_deg, date);
  } else {
    std::snprintf(buf, sizeof buf, "%sRMC,%s,V,,,,,,,%s,,", t.c_str(), time, date);
  }
  out += frame(buf);
  if (config_.vtg) {
    if (fix) {
      std::snprintf(buf, sizeof buf, "%sVTG,%.2f,T,,M,%.2f,N,%.1f,K", t.c_str(), s.track_deg,
                    s.speed_mps * kKnotPerMps, s.speed_mps * 3.6);
    } else {
      std::snprintf(buf, sizeof buf, "%sVTG,,T,,M,,N,,K", t.c_str());
    }
    out += frame(buf);
  }
  return out;
}

}  // namespace pointing::fakes::gps
