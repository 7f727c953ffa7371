// SKY-8: the 1976 US Standard Atmosphere against its own published table (NOAA-S/T 76-1562,
// Table I; temperatures are molecular-scale, which differ from kinetic by the M/M0 ratio only above
// 80 km: 186.946 K vs 186.87 K at 86 km; geometric altitudes).
#include <cmath>

#include <gtest/gtest.h>

#include "daemon/sky/atmosphere.hpp"

namespace pointing::sky {
namespace {

struct Row {
  double z_m;
  double p_pa;
  double t_k;
};

TEST(StdAtmosphere, MatchesPublishedTable) {
  const Row rows[] = {{0, 101325.0, 288.150},   {5000, 54048.0, 255.676}, {11000, 22699.9, 216.774},
                      {20000, 5529.3, 216.650}, {30000, 1197.0, 226.509}, {40000, 287.14, 250.350},
                      {50000, 79.779, 270.650}, {60000, 21.958, 247.021}, {80000, 1.0524, 198.639},
                      {86000, 0.37338, 186.946}};
  for (const auto& r : rows) {
    const auto a = us_standard_atmosphere_1976(r.z_m);
    EXPECT_NEAR(a.pressure_hpa * 100.0, r.p_pa, r.p_pa * 1e-3) << r.z_m;
    EXPECT_NEAR(a.temperature_c + 273.15, r.t_k, 0.05) << r.z_m;
    EXPECT_FALSE(a.clamped);
  }
}

TEST(StdAtmosphere, ClampsOutsideModel) {
  const auto hi = us_standard_atmosphere_1976(120'000.0);
  EXPECT_TRUE(hi.clamped);
  EXPECT_NEAR(hi.pressure_hpa, us_standard_atmosphere_1976(86'000.0).pressure_hpa, 1e-12);
  EXPECT_TRUE(us_standard_atmosphere_1976(-10'000.0).clamped);
  EXPECT_TRUE(us_standard_atmosphere_1976(std::nan("")).clamped);
}

TEST(StdAtmosphere, PressureFallsMonotonically) {
  double last = 1e9;
  for (double z = -4000.0; z <= 86000.0; z += 250.0) {
    const double p = us_standard_atmosphere_1976(z).pressure_hpa;
    EXPECT_LT(p, last) << z;
    last = p;
  }
}

}  // namespace
}  // namespace pointing::sky
