#pragma once
// World Magnetic Model 2025 (NOAA NCEI / BGS, "The US/UK World Magnetic Model for 2025-2030:
// Technical Report", eqs. 7-19): spherical harmonics to degree 12 with linear secular variation,
// evaluated at a geodetic position. Replaces the paper's constant -1 deg 33' declination (§2.3).
// The coefficients are data (daemon/sky/data/WMM2025.COF), loaded once at start-up from a path the
// caller gives; evaluation is allocation-free.
#include <array>
#include <istream>
#include <string>

#include "daemon/common/result.hpp"

namespace pointing::sky {

struct MagneticField {
  double x_nt = 0.0;              // north
  double y_nt = 0.0;              // east
  double z_nt = 0.0;              // down
  double h_nt = 0.0;              // horizontal intensity
  double f_nt = 0.0;              // total intensity
  double decl_deg = 0.0;          // declination D, east of true north positive
  double incl_deg = 0.0;          // inclination I, down positive
  bool outside_validity = false;  // decimal year outside [epoch, epoch + 5): a warning
};

class WmmModel {
 public:
  static constexpr int kMaxDegree = 12;

  // Parses a NOAA .COF file: header "epoch name date", then "n m g h gdot hdot" rows, ended by 9999...
  static Result<WmmModel, std::string> parse(std::istream& cof);
  static Result<WmmModel, std::string> load(const std::string& path);

  // lat/lon geodetic WGS-84 (deg), height above the ellipsoid (m), decimal year (time_scales.hpp).
  MagneticField field(double lat_deg, double lon_deg, double height_m, double decimal_year) const noexcept;

  double epoch() const noexcept { return epoch_; }
  const std::string& name() const noexcept { return name_; }

 private:
  static constexpr int kN = kMaxDegree + 1;
  double epoch_ = 0.0;
  std::string name_;
  std::array<std::array<double, kN>, kN> g_{}, h_{}, gdot_{}, hdot_{};  // [n][m], nT and nT/yr
};

}  // namespace pointing::sky
