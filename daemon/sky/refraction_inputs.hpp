#pragma once
// Resolves the Weather the caller gave into the four numbers eraRefco needs: configured values
// win, missing ones come from the 1976 US Standard Atmosphere at the site's height.
#include "daemon/sky/sky_types.hpp"

namespace pointing::sky {

struct RefractionInputs {
  double pressure_hpa = 0.0;  // 0 switches refraction off (eraRefco returns A = B = 0)
  double temperature_c = 15.0;
  double rel_humidity = 0.0;
  double wavelength_um = 0.55;
  bool pressure_from_std_atmosphere = false;
  bool temperature_from_std_atmosphere = false;
};

RefractionInputs resolve_refraction(const Site& site, const Weather& weather) noexcept;

}  // namespace pointing::sky
