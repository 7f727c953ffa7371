#include "daemon/sky/refraction_inputs.hpp"

#include "daemon/sky/atmosphere.hpp"

namespace pointing::sky {

RefractionInputs resolve_refraction(const Site& site, const Weather& weather) noexcept {
  RefractionInputs r;
  r.rel_humidity = weather.rel_humidity;
  r.wavelength_um = weather.wavelength_um;
  const bool need_std = !weather.pressure_hpa || !weather.temperature_c;
  const StdAtmosphere std_atm = need_std ? us_standard_atmosphere_1976(site.height_m) : StdAtmosphere{};
  if (weather.pressure_hpa) {
    r.pressure_hpa = *weather.pressure_hpa;
  } else {
    r.pressure_hpa = std_atm.pressure_hpa;
    r.pressure_from_std_atmosphere = true;
  }
  if (weather.temperature_c) {
    r.temperature_c = *weather.temperature_c;
  } else {
    r.temperature_c = std_atm.temperature_c;
    r.temperature_from_std_atmosphere = true;
  }
  return r;
}

}  // namespace pointing::sky
