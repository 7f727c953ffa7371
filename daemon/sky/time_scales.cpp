#include "daemon/sky/time_scales.hpp"

#include <erfa.h>

#include <charconv>
#include <cmath>
#include <cstdio>

namespace pointing::sky {
namespace {

constexpr std::int64_t kNsPerDay = 86'400LL * 1'000'000'000LL;
constexpr double kJdUnixEpoch = 2440587.5;  // JD of 1970-01-01T00:00:00 UTC
constexpr double kMjdUnixEpoch = 40587.0;   // MJD of the same instant

// Floor division so instants before 1970 still split into a day and a non-negative fraction.
std::int64_t floor_div(std::int64_t a, std::int64_t b) noexcept {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

bool parse_int(std::string_view s, int& out) {
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && p == s.data() + s.size();
}

}  // namespace

JulianDate utc_ns_to_jd(std::int64_t utc_ns) noexcept {
  const std::int64_t day = floor_div(utc_ns, kNsPerDay);
  const std::int64_t ns_of_day = utc_ns - day * kNsPerDay;
  return {kJdUnixEpoch + static_cast<double>(day),
          static_cast<double>(ns_of_day) / static_cast<double>(kNsPerDay)};
}

Result<TimeScales, SkyError> time_scales(std::int64_t utc_ns, double dut1_s) noexcept {
  TimeScales ts;
  ts.utc = utc_ns_to_jd(utc_ns);
  int st = eraUtctai(ts.utc.jd1, ts.utc.jd2, &ts.tai.jd1, &ts.tai.jd2);
  if (st < 0) return Unexpected(SkyError{SkyErrc::bad_time, "eraUtctai rejected the date"});
  ts.dubious_year = (st == 1);
  if (eraTaitt(ts.tai.jd1, ts.tai.jd2, &ts.tt.jd1, &ts.tt.jd2) < 0) {
    return Unexpected(SkyError{SkyErrc::bad_time, "eraTaitt failed"});
  }
  st = eraUtcut1(ts.utc.jd1, ts.utc.jd2, dut1_s, &ts.ut1.jd1, &ts.ut1.jd2);
  if (st < 0) return Unexpected(SkyError{SkyErrc::bad_time, "eraUtcut1 rejected the date"});
  return ts;
}

double decimal_year(std::int64_t utc_ns) noexcept {
  const JulianDate jd = utc_ns_to_jd(utc_ns);
  int iy = 0, im = 0, id = 0;
  double fd = 0.0;
  if (eraJd2cal(jd.jd1, jd.jd2, &iy, &im, &id, &fd) != 0) return std::nan("");
  double jan1_mjd0 = 0.0, jan1_mjd = 0.0, next_mjd = 0.0;
  eraCal2jd(iy, 1, 1, &jan1_mjd0, &jan1_mjd);
  eraCal2jd(iy + 1, 1, 1, &jan1_mjd0, &next_mjd);
  const double mjd_now = (jd.jd1 - 2400000.5) + jd.jd2;
  return iy + (mjd_now - jan1_mjd) / (next_mjd - jan1_mjd);
}

Result<std::int64_t, std::string> parse_iso8601_utc(std::string_view text) {
  const auto bad = [&](const char* why) {
    return Unexpected(std::string("bad UTC '") + std::string(text) + "': " + why +
                      " (want YYYY-MM-DDThh:mm:ss[.fff][Z])");
  };
  while (!text.empty() && (text.back() == ' ' || text.back() == '\r')) text.remove_suffix(1);
  if (!text.empty() && (text.back() == 'Z' || text.back() == 'z')) text.remove_suffix(1);
  if (text.size() < 19 || text[4] != '-' || text[7] != '-' || (text[10] != 'T' && text[10] != ' ') ||
      text[13] != ':' || text[16] != ':') {
    return bad("layout");
  }
  int y = 0, mo = 0, d = 0, h = 0, mi = 0, s = 0;
  if (!parse_int(text.substr(0, 4), y) || !parse_int(text.substr(5, 2), mo) ||
      !parse_int(text.substr(8, 2), d) || !parse_int(text.substr(11, 2), h) ||
      !parse_int(text.substr(14, 2), mi) || !parse_int(text.substr(17, 2), s)) {
    return bad("non-digit field");
  }
  if (h > 23 || mi > 59 || s > 59) return bad("time of day out of range (leap second 60 not representable)");
  std::int64_t frac_ns = 0;
  if (text.size() > 19) {
    if (text[19] != '.') return bad("trailing characters");
    std::int64_t scale = 100'000'000;
    for (std::size_t i = 20; i < text.size(); ++i) {
      const char c = text[i];
      if (c < '0' || c > '9') return bad("non-digit fraction");
      frac_ns += (c - '0') * scale;
      scale /= 10;
    }
  }
  double mjd0 = 0.0, mjd = 0.0;
  if (eraCal2jd(y, mo, d, &mjd0, &mjd) != 0) return bad("invalid calendar date");
  const auto day = static_cast<std::int64_t>(mjd - kMjdUnixEpoch);
  return day * kNsPerDay + ((h * 60LL + mi) * 60LL + s) * 1'000'000'000LL + frac_ns;
}

std::string format_iso8601_utc(std::int64_t utc_ns) {
  const std::int64_t day = floor_div(utc_ns, kNsPerDay);
  const std::int64_t ns = utc_ns - day * kNsPerDay;
  int iy = 0, im = 0, id = 0;
  double fd = 0.0;
  eraJd2cal(kJdUnixEpoch + static_cast<double>(day), 0.0, &iy, &im, &id, &fd);
  const std::int64_t ms = ns / 1'000'000;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02lld:%02lld:%02lld.%03lldZ", iy, im, id,
                static_cast<long long>(ms / 3'600'000), static_cast<long long>(ms / 60'000 % 60),
                static_cast<long long>(ms / 1000 % 60), static_cast<long long>(ms % 1000));
  return buf;
}

}  // namespace pointing::sky
