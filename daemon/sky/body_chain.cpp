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

bool body_barycentric_au(Body b, double tdb1, double tdb2, double pos_au[3]) noexcept {
  double pvh[2][3];
  double pvb[2][3];
  if (eraEpv00(tdb1, tdb2, pvh, pvb) < 0) return false;
  double sun[3];
  eraPmp(pvb[0], pvh[0], sun);  // Sun barycentric = Earth barycentric - Earth heliocentric
  if (b == Body::sun) {
    eraCp(sun, pos_au);
    return true;
  }
  if (b == Body::moon) {
    double pvm[2][3];
    eraMoon98(tdb1, tdb2, pvm);  // geocentric, GCRS axes
    eraPpp(pvb[0], pvm[0], pos_au);
    return true;
  }
  double pvp[2][3];
  if (eraPlan94(tdb1, tdb2, plan94_number(b), pvp) < 0) return false;  // heliocentric, J2000 ~ ICRS
  eraPpp(sun, pvp[0], pos_au);
  return true;
}

bool body_cirs(Body b, const JulianDate& tt, eraASTROM astrom, double cirs_unit[3]) noexcept {
  // Light time: the body is seen where it was tau ago; converges to < 1 ns in 3-4 passes.
  double pos[3];
  double rel[3];
  double tau_d = 0.0;
  double dist_au = 0.0;
  for (int i = 0; i < 8; ++i) {
    if (!body_barycentric_au(b, tt.jd1, tt.jd2 - tau_d, pos)) return false;
    eraPmp(pos, astrom.eb, rel);
    dist_au = eraPm(rel);
    const double tau_new = dist_au * kLightDaysPerAu;
    const bool done = std::fabs(tau_new - tau_d) < 1e-14;
    tau_d = tau_new;
    if (done) break;
  }
  if (!body_barycentric_au(b, tt.jd1, tt.jd2 - tau_d, pos)) return false;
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
