#include "daemon/sky/atmosphere.hpp"

#include <array>
#include <cmath>

namespace pointing::sky {
namespace {

// US Standard Atmosphere 1976, Table 4 (layer bases in geopotential km', lapse rates in K/km',
// base temperatures) and the base pressures that follow from integrating the hydrostatic equation
// from 101325 Pa at sea level (Table I of the same report lists them).
struct Layer {
  double base_km;  // geopotential height H_b (km')
  double lapse_k_per_km;
  double base_t_k;
  double base_p_pa;
};
constexpr std::array<Layer, 7> kLayers{{
    {0.0, -6.5, 288.15, 101325.0},
    {11.0, 0.0, 216.65, 22632.06},
    {20.0, 1.0, 216.65, 5474.889},
    {32.0, 2.8, 228.65, 868.0187},
    {47.0, 0.0, 270.65, 110.9063},
    {51.0, -2.8, 270.65, 66.93887},
    {71.0, -2.0, 214.65, 3.956420},
}};
constexpr double kR0Km = 6356.766;          // effective Earth radius for geopotential (eq. 18)
constexpr double kGmrKPerKm = 34.1632;      // g0 * M0 / R* = 9.80665 * 28.9644 / 8314.32 (K/km')
constexpr double kTopGeometricM = 86000.0;  // the seven-layer model ends at 86 km geometric
constexpr double kBottomGeometricM = -5000.0;

}  // namespace

StdAtmosphere us_standard_atmosphere_1976(double height_m) noexcept {
  StdAtmosphere out;
  double z_m = height_m;
  if (!(z_m <= kTopGeometricM)) {  // also catches NaN
    z_m = kTopGeometricM;
    out.clamped = true;
  } else if (z_m < kBottomGeometricM) {
    z_m = kBottomGeometricM;
    out.clamped = true;
  }
  const double z_km = z_m / 1000.0;
  const double h_km = kR0Km * z_km / (kR0Km + z_km);  // geopotential height (eq. 18)
  std::size_t i = kLayers.size() - 1;
  while (i > 0 && h_km < kLayers[i].base_km) --i;
  const Layer& b = kLayers[i];
  const double dh = h_km - b.base_km;
  const double t_k = b.base_t_k + b.lapse_k_per_km * dh;
  double p_pa = 0.0;
  if (b.lapse_k_per_km == 0.0) {
    p_pa = b.base_p_pa * std::exp(-kGmrKPerKm * dh / b.base_t_k);  // eq. 33b
  } else {
    p_pa = b.base_p_pa * std::pow(b.base_t_k / t_k, kGmrKPerKm / b.lapse_k_per_km);  // eq. 33a
  }
  out.pressure_hpa = p_pa / 100.0;
  out.temperature_c = t_k - 273.15;
  return out;
}

}  // namespace pointing::sky
