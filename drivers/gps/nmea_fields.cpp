#include "drivers/gps/nmea_fields.hpp"

#include <charconv>
#include <cmath>

namespace pointing::drivers::gps {
namespace {

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

int two_digits(std::string_view s) { return (s[0] - '0') * 10 + (s[1] - '0'); }

// "ddmm.mmmm" / "dddmm.mmmm": NMEA fixes the degree width (2 for latitude, 3 for longitude), but
// some receivers drop leading zeros, so split by value: the last two integer digits are minutes.
std::optional<double> parse_deg_min(std::string_view value, double max_deg) {
  const auto v = parse_decimal(value);
  if (!v || *v < 0.0) return std::nullopt;
  const std::size_t point = value.find('.');
  const std::size_t int_digits = point == std::string_view::npos ? value.size() : point;
  if (int_digits < 3) return std::nullopt;  // at least one degree digit and two minute digits
  const double deg = std::floor(*v / 100.0);
  const double min = *v - deg * 100.0;
  if (min >= 60.0) return std::nullopt;
  const double out = deg + min / 60.0;
  if (out > max_deg) return std::nullopt;
  return out;
}

}  // namespace

std::optional<double> parse_decimal(std::string_view field) {
  if (field.empty()) return std::nullopt;
  const char* first = field.data();
  const char* last = field.data() + field.size();
  if (*first == '+') ++first;  // from_chars rejects '+'; some receivers print "+12.3"
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::fixed);
  if (ec != std::errc{} || ptr != last || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<int> parse_uint(std::string_view field) {
  if (!all_digits(field) || field.size() > 9) return std::nullopt;
  int value = 0;
  std::from_chars(field.data(), field.data() + field.size(), value);
  return value;
}

std::optional<double> parse_latitude(std::string_view value, std::string_view hemisphere) {
  if (hemisphere != "N" && hemisphere != "S") return std::nullopt;
  const auto deg = parse_deg_min(value, 90.0);
  if (!deg) return std::nullopt;
  return hemisphere == "S" ? -*deg : *deg;
}

std::optional<double> parse_longitude(std::string_view value, std::string_view hemisphere) {
  if (hemisphere != "E" && hemisphere != "W") return std::nullopt;
  const auto deg = parse_deg_min(value, 180.0);
  if (!deg) return std::nullopt;
  return hemisphere == "W" ? -*deg : *deg;
}

std::optional<std::int64_t> parse_time_of_day_ns(std::string_view field) {
  if (field.size() < 6 || !all_digits(field.substr(0, 6))) return std::nullopt;
  const int hh = two_digits(field.substr(0, 2));
  const int mm = two_digits(field.substr(2, 2));
  const int ss = two_digits(field.substr(4, 2));
  if (hh > 23 || mm > 59 || ss > 60) return std::nullopt;
  std::int64_t frac_ns = 0;
  if (field.size() > 6) {
    if (field[6] != '.') return std::nullopt;
    const std::string_view frac = field.substr(7);
    if (!frac.empty() && !all_digits(frac)) return std::nullopt;
    std::int64_t scale = 100'000'000;  // first fractional digit is tenths of a second
    for (char c : frac) {
      if (scale == 0) break;  // below a nanosecond: ignore
      frac_ns += (c - '0') * scale;
      scale /= 10;
    }
  }
  return ((hh * 60LL + mm) * 60LL + ss) * 1'000'000'000LL + frac_ns;
}

std::optional<CivilDate> parse_ddmmyy(std::string_view field) {
  if (field.size() != 6 || !all_digits(field)) return std::nullopt;
  CivilDate d;
  d.day = two_digits(field.substr(0, 2));
  d.month = two_digits(field.substr(2, 2));
  const int yy = two_digits(field.substr(4, 2));
  d.year = yy < 69 ? 2000 + yy : 1900 + yy;
  if (d.month < 1 || d.month > 12 || d.day < 1 || d.day > 31) return std::nullopt;
  return d;
}

// Civil <-> day count over 400-year eras (146097 days each), March-based years so that the
// leap day is the last day of the year.
std::int64_t days_from_civil(const CivilDate& date) {
  const std::int64_t y = date.year - (date.month <= 2 ? 1 : 0);
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t mp = (date.month + 9) % 12;  // March = 0
  const std::int64_t doy = (153 * mp + 2) / 5 + date.day - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;  // 719468 = days from 0000-03-01 to 1970-01-01
}

CivilDate civil_from_days(std::int64_t days) {
  const std::int64_t z = days + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  CivilDate d;
  d.day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  d.month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  d.year = static_cast<int>(yoe + era * 400 + (d.month <= 2 ? 1 : 0));
  return d;
}

}  // namespace pointing::drivers::gps
