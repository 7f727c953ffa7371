#include "daemon/sky/body_chain.hpp"

#include <erfa.h>
#include <erfam.h>

#include <cmath>

namespace pointing::sky::detail {
namespace {

// eraPlan94 planet numbers (ERFA plan94.c: 1 Mercury, 2 Venus, 3 EMB, 4 Mars, ..., 8 Neptune).
int plan94_number(Body b) noexcept {
  switch (b) {
    case Body::mercury:
      return 1;
    case Body::venus:
      return 2;
    case Body::mars:
      return 4;
    case Body::jupiter:
      return 5;
    case Body::saturn:
      return 6;
    case Body::uranus:
      return 7;
    case Body::neptune:
      return 8;
    default:
      return 0;
  }
}

constexpr double kLightDaysPerAu = ERFA_AULT / ERFA_DAYSEC;  // light time for 1 AU, in days

}  // namespace

bool earth_state(double tdb1, double tdb2, EarthState& e) noexcept {
  e.tdb1 = tdb1;
  e.tdb2 = tdb2;
  return eraEpv00(tdb1, tdb2, e.pvh, e.pvb) >= 0;
}

bool body_barycentric_au(Body b, const EarthState& e, double dt_days, double pos_au[3]) noexcept {
  // Earth and Sun barycentric positions move linearly over the light time: the Sun's barycentric
  // acceleration (~2e-7 m/s^2, Jupiter) leaves < 30 m after Neptune's 4 h; the Earth's (6e-3 m/s^2)
  // < 1 cm over the Moon's 1.3 s. So eraEpv00 (27 us) runs once per chain.
  double earth[3];
  double sun[3];
  for (int i = 0; i < 3; ++i) {
    earth[i] = e.pvb[0][i] + e.pvb[1][i] * dt_days;
    sun[i] = (e.pvb[0][i] - e.pvh[0][i]) + (e.pvb[1][i] - e.pvh[1][i]) * dt_days;  // = Earth bary - helio
  }
  if (b == Body::sun) {
    eraCp(sun, pos_au);
    return true;
  }
  if (b == Body::moon) {
    double pvm[2][3];
    eraMoon98(e.tdb1, e.tdb2 + dt_days, pvm);  // geocentric, GCRS axes
    eraPpp(earth, pvm[0], pos_au);
    return true;
  }
  double pvp[2][3];
  if (eraPlan94(e.tdb1, e.tdb2 + dt_days, plan94_number(b), pvp) < 0) return false;  // heliocentric, ~ICRS
  eraPpp(sun, pvp[0], pos_au);
  return true;
}

bool body_cirs(Body b, const JulianDate& tt, eraASTROM astrom, double cirs_unit[3]) noexcept {
  // Light time: the body is seen where it was tau ago; converges to < 1 ns in 3-4 passes.
  EarthState earth;
  if (!earth_state(tt.jd1, tt.jd2, earth)) return false;
  double pos[3];
  double rel[3];
  double tau_d = 0.0;
  double dist_au = 0.0;
  for (int i = 0; i < 8; ++i) {
    if (!body_barycentric_au(b, earth, -tau_d, pos)) return false;
    eraPmp(pos, astrom.eb, rel);
    dist_au = eraPm(rel);
    const double tau_new = dist_au * kLightDaysPerAu;
    const bool done = std::fabs(tau_new - tau_d) < 1e-14;
    tau_d = tau_new;
    if (done) break;
  }
  if (!body_barycentric_au(b, earth, -tau_d, pos)) return false;
  eraPmp(pos, astrom.eb, rel);
  double pco[3];
  eraPn(rel, &dist_au, pco);

  double pnat[3];
  if (b == Body::sun) {
    eraCp(pco, pnat);  // the Sun's own light is not deflected by the Sun
  } else {
    // Sun-to-body vector = (observer - Sun) + (body - observer).
    double sun_to_obs[3];
    double sun_to_body[3];
    double q[3];
    double q_norm = 0.0;
    eraSxp(astrom.em, astrom.eh, sun_to_obs);
    eraPpp(sun_to_obs, rel, sun_to_body);
    eraPn(sun_to_body, &q_norm, q);
    // eraLd's dlim 1e-6 avoids the singularity at the limb (ERFA ld.c note 4); bm = 1 solar mass.
    eraLd(1.0, pco, q, astrom.eh, astrom.em, 1e-6, pnat);
  }
  double ppr[3];
  eraAb(pnat, astrom.v, astrom.em, astrom.bm1, ppr);
  double pi[3];
  eraRxp(astrom.bpn, ppr, pi);
  double r = 0.0;
  eraPn(pi, &r, cirs_unit);
  return true;
}

}  // namespace pointing::sky::detail
