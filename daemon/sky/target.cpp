#include "daemon/sky/target.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>

namespace pointing::sky {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool to_double(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && p == s.data() + s.size() && std::isfinite(out);
}

// Splits "a<sep>b<sep>c" where separators are any of the unit letters, ':', ' ', degree sign or
// quotes, into up to three unsigned numbers. Returns the count, or -1 when malformed.
int split_sexagesimal(std::string_view s, std::array<double, 3>& v, bool& negative) {
  s = trim(s);
  negative = false;
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  int n = 0;
  std::size_t i = 0;
  while (i < s.size()) {
    std::size_t j = i;
    while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.')) ++j;
    if (j == i) return -1;
    if (n == 3) return -1;
    if (!to_double(s.substr(i, j - i), v[static_cast<std::size_t>(n)])) return -1;
    ++n;
    // Skip one separator run: unit letters, ':', spaces, quotes, UTF-8 degree sign (0xC2 0xB0).
    std::size_t k = j;
    while (k < s.size() && !std::isdigit(static_cast<unsigned char>(s[k]))) {
      const char c = s[k];
      const bool ok = c == 'h' || c == 'd' || c == 'm' || c == 's' || c == ':' || c == ' ' || c == '\'' ||
                      c == '"' || static_cast<unsigned char>(c) == 0xC2 ||
                      static_cast<unsigned char>(c) == 0xB0;
      if (!ok || c == '-' || c == '+') return -1;
      ++k;
    }
    i = k;
  }
  return n;
}

bool looks_sexagesimal(std::string_view s) {
  for (char c : s) {
    if (c == ':' || c == 'h' || c == 'd' || c == 'm' || c == 's' || c == '\'' || c == '"' ||
        static_cast<unsigned char>(c) == 0xB0)
      return true;
  }
  return trim(s).find(' ') != std::string_view::npos;
}

// Combines up to three parts; minutes and seconds must be < 60 when a higher part exists.
Result<double, std::string> combine(const std::array<double, 3>& v, int n, std::string_view what) {
  for (int i = 1; i < n; ++i) {
    if (v[static_cast<std::size_t>(i)] >= 60.0) {
      return Unexpected(std::string(what) + ": minutes/seconds must be below 60");
    }
  }
  double x = v[0];
  if (n > 1) x += v[1] / 60.0;
  if (n > 2) x += v[2] / 3600.0;
  return x;
}

}  // namespace

TargetSpec TargetSpec::icrs(double ra, double dec) noexcept {
  TargetSpec t;
  t.kind = TargetKind::icrs;
  t.ra_deg = ra;
  t.dec_deg = dec;
  return t;
}
TargetSpec TargetSpec::apparent(double ra, double dec) noexcept {
  TargetSpec t = icrs(ra, dec);
  t.kind = TargetKind::apparent_of_date;
  return t;
}
TargetSpec TargetSpec::of_body(Body b) noexcept {
  TargetSpec t;
  t.kind = TargetKind::body;
  t.body = b;
  return t;
}
TargetSpec TargetSpec::fixed(double az, double el) noexcept {
  TargetSpec t;
  t.kind = TargetKind::fixed_azel;
  t.az_deg = az;
  t.el_deg = el;
  return t;
}
TargetSpec TargetSpec::stowed(double az, double el) noexcept {
  TargetSpec t = fixed(az, el);
  t.kind = TargetKind::stow;
  return t;
}

Result<double, std::string> parse_ra(std::string_view text) {
  const std::string quoted = "RA '" + std::string(text) + "'";
  double deg = 0.0;
  if (!looks_sexagesimal(text)) {
    if (!to_double(text, deg)) return Unexpected(quoted + ": not a number (degrees) nor h:m:s");
  } else {
    std::array<double, 3> v{};
    bool neg = false;
    const int n = split_sexagesimal(text, v, neg);
    if (n < 1 || neg) return Unexpected(quoted + ": want hours as 5h45m04.6s or 05:45:04.6");
    auto h = combine(v, n, quoted);
    if (!h) return Unexpected(h.error());
    if (*h >= 24.0) return Unexpected(quoted + ": hours must be below 24");
    deg = *h * 15.0;
  }
  if (deg < 0.0 || deg >= 360.0) return Unexpected(quoted + ": must be in [0, 360) degrees");
  return deg;
}

Result<double, std::string> parse_dec(std::string_view text) {
  const std::string quoted = "Dec '" + std::string(text) + "'";
  double deg = 0.0;
  if (!looks_sexagesimal(text)) {
    if (!to_double(text, deg)) return Unexpected(quoted + ": not a number (degrees) nor d:m:s");
  } else {
    std::array<double, 3> v{};
    bool neg = false;
    const int n = split_sexagesimal(text, v, neg);
    if (n < 1) return Unexpected(quoted + ": want degrees as +23d23m24s or +23:23:24");
    auto d = combine(v, n, quoted);
    if (!d) return Unexpected(d.error());
    deg = neg ? -*d : *d;
  }
  if (deg < -90.0 || deg > 90.0) return Unexpected(quoted + ": must be in [-90, 90] degrees");
  return deg;
}

namespace {
constexpr std::array<std::pair<const char*, Body>, 9> kBodies{{{"sun", Body::sun},
                                                               {"moon", Body::moon},
                                                               {"mercury", Body::mercury},
                                                               {"venus", Body::venus},
                                                               {"mars", Body::mars},
                                                               {"jupiter", Body::jupiter},
                                                               {"saturn", Body::saturn},
                                                               {"uranus", Body::uranus},
                                                               {"neptune", Body::neptune}}};
}  // namespace

Result<Body, std::string> parse_body(std::string_view text) {
  std::string lower;
  for (char c : trim(text)) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& [name, b] : kBodies) {
    if (lower == name) return b;
  }
  return Unexpected("unknown body '" + std::string(text) +
                    "' (sun, moon, mercury..neptune; not earth, pluto)");
}

const char* to_string(Body b) noexcept {
  for (const auto& [name, body] : kBodies) {
    if (body == b) return name;
  }
  return "unknown";
}

const char* to_string(TargetKind k) noexcept {
  switch (k) {
    case TargetKind::icrs:
      return "icrs";
    case TargetKind::apparent_of_date:
      return "apparent_of_date";
    case TargetKind::body:
      return "body";
    case TargetKind::fixed_azel:
      return "fixed_azel";
    case TargetKind::stow:
      return "stow";
  }
  return "unknown";
}

Result<void, std::string> validate(const TargetSpec& t) {
  const auto bad = [](const char* s) { return Unexpected(std::string(s)); };
  switch (t.kind) {
    case TargetKind::icrs:
    case TargetKind::apparent_of_date:
      if (!(t.ra_deg >= 0.0 && t.ra_deg < 360.0)) return bad("ra_deg must be in [0, 360)");
      if (!(t.dec_deg >= -90.0 && t.dec_deg <= 90.0)) return bad("dec_deg must be in [-90, 90]");
      if (!(t.parallax_mas >= 0.0 && t.parallax_mas < 1000.0))
        return bad("parallax_mas must be in [0, 1000)");
      if (!std::isfinite(t.pm_ra_cosdec_mas_yr) || !std::isfinite(t.pm_dec_mas_yr) ||
          !std::isfinite(t.rv_kms)) {
        return bad("proper motion and radial velocity must be finite");
      }
      return {};
    case TargetKind::body:
      return {};
    case TargetKind::fixed_azel:
    case TargetKind::stow:
      if (!(t.az_deg >= 0.0 && t.az_deg < 360.0)) return bad("az_deg must be in [0, 360)");
      if (!(t.el_deg >= -90.0 && t.el_deg <= 90.0)) return bad("el_deg must be in [-90, 90]");
      return {};
  }
  return bad("unknown target kind");
}

}  // namespace pointing::sky
