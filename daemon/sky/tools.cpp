#include "daemon/sky/tools.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/sky/observed.hpp"
#include "daemon/sky/time_scales.hpp"

namespace pointing::sky {
namespace {

std::vector<std::string_view> split_csv(std::string_view line) {
  std::vector<std::string_view> f;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      f.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
  return f;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Column lookup by header name.
class Columns {
 public:
  explicit Columns(std::string_view header) {
    for (auto f : split_csv(header)) names_.emplace_back(trim(f));
  }
  int find(std::string_view name) const {
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (names_[i] == name) return static_cast<int>(i);
    }
    return -1;
  }

 private:
  std::vector<std::string> names_;
};

bool get_double(const std::vector<std::string_view>& f, int col, double& out) {
  if (col < 0 || static_cast<std::size_t>(col) >= f.size()) return false;
  std::string_view s = trim(f[static_cast<std::size_t>(col)]);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && p == s.data() + s.size();
}

std::string fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// Reads lines until the header: comments are echoed. Returns false at end of input.
bool read_header(std::istream& csv, std::ostream& out, std::string& header) {
  std::string line;
  while (std::getline(csv, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line.front() == '#') {
      out << line << '\n';
      continue;
    }
    if (trim(line).empty()) continue;
    header = line;
    return true;
  }
  return false;
}

Result<TargetSpec, std::string> row_target(const std::vector<std::string_view>& f, int c_target, int c_ra,
                                           int c_dec, const int c_pm[4]) {
  if (c_target < 0 || static_cast<std::size_t>(c_target) >= f.size()) {
    return Unexpected(std::string("missing target"));
  }
  const std::string_view kind = trim(f[static_cast<std::size_t>(c_target)]);
  if (kind == "icrs" || kind == "apparent_of_date" || kind == "apparent") {
    double ra = 0.0, dec = 0.0;
    if (!get_double(f, c_ra, ra) || !get_double(f, c_dec, dec)) {
      return Unexpected(std::string("bad ra_deg/dec_deg"));
    }
    TargetSpec t = (kind == "icrs") ? TargetSpec::icrs(ra, dec) : TargetSpec::apparent(ra, dec);
    double* dst[4] = {&t.pm_ra_cosdec_mas_yr, &t.pm_dec_mas_yr, &t.parallax_mas, &t.rv_kms};
    for (int k = 0; k < 4; ++k) {
      if (c_pm[k] >= 0 && !get_double(f, c_pm[k], *dst[k])) {
        return Unexpected(std::string("bad proper motion/parallax/rv column"));
      }
    }
    return t;
  }
  auto body = parse_body(kind);
  if (!body) return Unexpected(body.error());
  return TargetSpec::of_body(*body);
}

}  // namespace

int run_sky_cases(std::istream& csv, std::ostream& out, std::ostream& err) {
  std::string header;
  if (!read_header(csv, out, header)) {
    err << "sky cases: no header line\n";
    return 2;
  }
  const Columns cols(header);
  const int c_utc = cols.find("utc"), c_lat = cols.find("lat_deg"), c_lon = cols.find("lon_deg"),
            c_h = cols.find("height_m"), c_p = cols.find("pressure_hpa"), c_t = cols.find("temperature_c"),
            c_rh = cols.find("rel_humidity"), c_wl = cols.find("wavelength_um"),
            c_target = cols.find("target"), c_ra = cols.find("ra_deg"), c_dec = cols.find("dec_deg");
  const int c_pm[4] = {cols.find("pm_ra_cosdec_mas_yr"), cols.find("pm_dec_mas_yr"),
                       cols.find("parallax_mas"), cols.find("rv_kms")};
  if (c_utc < 0 || c_lat < 0 || c_lon < 0 || c_h < 0 || c_p < 0 || c_t < 0 || c_target < 0) {
    err << "sky cases: header needs utc,lat_deg,lon_deg,height_m,pressure_hpa,temperature_c,target\n";
    return 2;
  }
  out << header << ",az_deg,el_deg\n";
  int failures = 0;
  int lineno = 0;
  std::string line;
  while (std::getline(csv, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line.front() == '#') {
      out << line << '\n';
      continue;
    }
    if (trim(line).empty()) continue;
    const auto f = split_csv(line);
    std::string problem;
    Site site;
    Weather w;
    double p = 0.0, t = 15.0, rh = 0.0, wl = 0.55;
    auto utc = (static_cast<std::size_t>(c_utc) < f.size())
                   ? parse_iso8601_utc(trim(f[static_cast<std::size_t>(c_utc)]))
                   : Result<std::int64_t, std::string>(Unexpected(std::string("missing utc")));
    auto target = row_target(f, c_target, c_ra, c_dec, c_pm);
    if (!utc) {
      problem = utc.error();
    } else if (!get_double(f, c_lat, site.lat_deg) || !get_double(f, c_lon, site.lon_deg) ||
               !get_double(f, c_h, site.height_m) || !get_double(f, c_p, p) || !get_double(f, c_t, t)) {
      problem = "bad site or weather field";
    } else if (!target) {
      problem = target.error();
    } else {
      if (c_rh >= 0 && !get_double(f, c_rh, rh)) problem = "bad rel_humidity";
      if (c_wl >= 0 && !get_double(f, c_wl, wl)) problem = "bad wavelength_um";
    }
    if (problem.empty()) {
      w.pressure_hpa = p;
      w.temperature_c = t;
      w.rel_humidity = rh;
      w.wavelength_um = wl;
      const auto place = observe(*target, *utc, site, w);
      if (place) {
        out << line << ',' << fmt(place->az_deg, 8) << ',' << fmt(place->el_deg, 8) << '\n';
        continue;
      }
      problem = place.error().detail;
    }
    ++failures;
    err << "sky cases: data line " << lineno << ": " << problem << '\n';
    out << line << ",nan,nan\n";
  }
  return failures == 0 ? 0 : 1;
}

int run_magvar_cases(const WmmModel& model, std::istream& csv, std::ostream& out, std::ostream& err) {
  std::string header;
  if (!read_header(csv, out, header)) {
    err << "magvar cases: no header line\n";
    return 2;
  }
  const Columns cols(header);
  const int c_y = cols.find("decimal_year"), c_h = cols.find("height_km"), c_lat = cols.find("lat_deg"),
            c_lon = cols.find("lon_deg");
  if (c_y < 0 || c_h < 0 || c_lat < 0 || c_lon < 0) {
    err << "magvar cases: header needs decimal_year,height_km,lat_deg,lon_deg\n";
    return 2;
  }
  out << header << ",decl_deg\n";
  int failures = 0;
  int lineno = 0;
  std::string line;
  while (std::getline(csv, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line.front() == '#') {
      out << line << '\n';
      continue;
    }
    if (trim(line).empty()) continue;
    const auto f = split_csv(line);
    double y = 0, h = 0, lat = 0, lon = 0;
    if (!get_double(f, c_y, y) || !get_double(f, c_h, h) || !get_double(f, c_lat, lat) ||
        !get_double(f, c_lon, lon) || !(lat >= -90.0 && lat <= 90.0)) {
      ++failures;
      err << "magvar cases: data line " << lineno << ": bad number\n";
      out << line << ",nan\n";
      continue;
    }
    const MagneticField m = model.field(lat, lon, h * 1000.0, y);
    if (m.outside_validity) {
      err << "magvar cases: data line " << lineno << ": warning: " << y << " outside " << model.name()
          << " validity [" << model.epoch() << ", " << model.epoch() + 5.0 << ")\n";
    }
    out << line << ',' << fmt(m.decl_deg, 6) << '\n';
  }
  return failures == 0 ? 0 : 1;
}

int run_plan(const ObservationPlan& plan, const Site& site, const Weather& weather, std::int64_t utc_from_ns,
             std::int64_t utc_to_ns, double step_s, std::ostream& out, const Eop& eop) {
  if (auto v = validate(plan); !v) {
    out << "# invalid plan: " << v.error() << '\n';
    return 2;
  }
  if (!(step_s > 0.0) || utc_to_ns < utc_from_ns) {
    out << "# invalid range: need from <= to and step_s > 0\n";
    return 2;
  }
  PlanSelector selector(plan, eop);
  out << "# plan from " << format_iso8601_utc(utc_from_ns) << " to " << format_iso8601_utc(utc_to_ns)
      << " every " << step_s << " s; site " << site.lat_deg << ' ' << site.lon_deg << ' ' << site.height_m
      << " m\n";
  out << "utc,observation,held,az_deg,el_deg,sun_sep_deg";
  for (const auto& o : plan.observations) out << ',' << o.name << "_az_deg," << o.name << "_el_deg";
  out << ",skipped\n";
  const auto step_ns = static_cast<std::int64_t>(std::llround(step_s * 1e9));
  std::optional<std::size_t> last;
  bool first = true;
  for (std::int64_t t = utc_from_ns; t <= utc_to_ns; t += step_ns) {
    const PlanChoice c = selector.select(t, site, weather);
    const std::string when = format_iso8601_utc(t);
    if (first || c.index != last) {
      out << "# " << when << " now observing: " << (c.index ? plan.observations[*c.index].name : "(nothing)")
          << '\n';
    }
    first = false;
    last = c.index;
    out << when << ',' << (c.index ? plan.observations[*c.index].name : "none") << ',' << (c.held ? 1 : 0)
        << ',' << (c.index ? fmt(c.place.az_deg, 4) : "") << ',' << (c.index ? fmt(c.place.el_deg, 4) : "")
        << ',' << (c.index ? fmt(c.sun_separation_deg, 3) : "");
    for (const auto& o : plan.observations) {
      const auto p = observe(o.target, t, site, weather, eop);
      out << ',' << (p ? fmt(p->az_deg, 4) : "nan") << ',' << (p ? fmt(p->el_deg, 4) : "nan");
    }
    out << ',';
    for (std::size_t k = 0; k < c.skipped.size(); ++k) {
      const SkipInfo& s = c.skipped[k];
      out << (k ? "|" : "") << plan.observations[s.index].name << ':' << to_string(s.reason) << ':'
          << fmt(s.value, 3) << ':' << fmt(s.limit, 3);
    }
    out << '\n';
  }
  return 0;
}

}  // namespace pointing::sky
