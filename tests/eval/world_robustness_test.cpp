// The estimator's robustness requirement (daemon/estimate/README.md): the estimator keeps the datasheet
// figures and the 6.21 m train of its config; the world it flies is noisier, longer or shorter, or its
// GPS later than it was told.
// Each mismatch alone must leave the filter stable and worsen no figure by more than 25 % of the
// matched world's on a typical seed. Each figure checked is the mean over three fresh seeds, and that
// mean scatters: over 200 draws of three seeds the noise, short-train and GPS latency cases had
// medians of 0.97-1.12 and largest means of 1.28-1.43. A three-seed mean is therefore held to 1.45,
// which those draws never reached. Of the cases below that do not meet the requirement, the float
// noise exceeds it by far (3-6x); the long train (median 1.10) passes on most draws but not on all.
// `pointing-eval robustness` prints the same table for one seed.
//
// The DISABLED_ tests state the part of the requirement the estimator does not meet yet (measured
// ratios in docs/CHANGELOG.md); each still runs with --gtest_also_run_disabled_tests.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "tests/estimate/test_seed.hpp"
#include "tests/eval/world_estimator_eval.hpp"

namespace pointing::eval {
namespace {

using estimate_test::fresh_seed;

constexpr double kMaxWorsening = 1.45;  // of a three-seed mean; the requirement is 1.25 typical
constexpr double kFloorDeg = 0.01;      // figures below this are noise-level: compared at it
constexpr double kStableDeg = 1.0;      // a filter that diverged is degrees off, not hundredths
constexpr double kDurationS = 60.0;
constexpr int kSeeds = 3;

struct Figures {
  double el_rms_deg = 0.0, az_rms_deg = 0.0, frame_stability_deg = 0.0;
};

// The mean figures over the seeds base_seed, base_seed + 1, …; fails the test if one run is not stable.
Figures mean_figures(const std::string& scenario, std::uint64_t base_seed, const WorldMismatch& mismatch,
                     const std::string& name) {
  Figures f;
  for (int i = 0; i < kSeeds; ++i) {
    const std::uint64_t seed = base_seed + static_cast<std::uint64_t>(i);
    const auto r = run_world_estimator(scenario, seed, kDurationS, false, mismatch);
    EXPECT_TRUE(r) << r.error();
    if (!r) return f;
    for (double v : {r->el_rms_deg, r->az_rms_deg, r->frame_stability_deg}) {
      EXPECT_TRUE(std::isfinite(v) && v < kStableDeg)
          << name << " seed " << seed << ": not stable (" << v << "°)";
    }
    f.el_rms_deg += r->el_rms_deg / kSeeds;
    f.az_rms_deg += r->az_rms_deg / kSeeds;
    f.frame_stability_deg += r->frame_stability_deg / kSeeds;
  }
  return f;
}

void expect_within_bound(const std::string& scenario, const std::string& name,
                         const WorldMismatch& mismatch) {
  WorldMismatch matched;
  matched.gps = true;
  const std::uint64_t seed = fresh_seed(name.c_str());  // the same seeds for both worlds
  const Figures base = mean_figures(scenario, seed, matched, name + " (matched)");
  const Figures r = mean_figures(scenario, seed, mismatch, name);
  auto ratio = [](double v, double b) { return std::max(v, kFloorDeg) / std::max(b, kFloorDeg); };
  std::printf("%s: worsening el %.3f az %.3f frames %.3f\n", name.c_str(),
              ratio(r.el_rms_deg, base.el_rms_deg), ratio(r.az_rms_deg, base.az_rms_deg),
              ratio(r.frame_stability_deg, base.frame_stability_deg));
  EXPECT_LE(ratio(r.el_rms_deg, base.el_rms_deg), kMaxWorsening)
      << name << ": el RMS " << r.el_rms_deg << "° against " << base.el_rms_deg << "°";
  EXPECT_LE(ratio(r.az_rms_deg, base.az_rms_deg), kMaxWorsening)
      << name << ": az RMS " << r.az_rms_deg << "° against " << base.az_rms_deg << "°";
  EXPECT_LE(ratio(r.frame_stability_deg, base.frame_stability_deg), kMaxWorsening)
      << name << ": frames " << r.frame_stability_deg << "° against " << base.frame_stability_deg << "°";
}

WorldMismatch with_gps() {
  WorldMismatch m;
  m.gps = true;
  return m;
}

TEST(WorldEstimatorRobustness, TurbulentWithEachSensorNoiseTwiceTheConfigured) {
  WorldMismatch m = with_gps();
  m.noise_factor = 2.0;
  expect_within_bound("turbulent", "robustness turbulent noise", m);
}

TEST(WorldEstimatorRobustness, TurbulentWithTheTrainThirtyPercentShorter) {
  WorldMismatch m = with_gps();
  m.train_length_factor = 0.7;
  expect_within_bound("turbulent", "robustness turbulent train short", m);
}

// Borderline: over 200 draws the three-seed mean's median was 1.10, but 7 draws exceeded 1.45 (the
// sway model is tuned to the 6.21 m train; a 8.1 m train swings 12 % slower).
TEST(WorldEstimatorRobustness, DISABLED_TurbulentWithTheTrainThirtyPercentLonger) {
  WorldMismatch m = with_gps();
  m.train_length_factor = 1.3;
  expect_within_bound("turbulent", "robustness turbulent train long", m);
}

// The receiver's lag is learned in flight (daemon/estimate/gps_latency_estimator.hpp).
TEST(WorldEstimatorRobustness, TurbulentWithAGpsLatencyOfHalfASecondItWasNotToldOf) {
  WorldMismatch m = with_gps();
  m.gps_latency_s = 0.5;
  expect_within_bound("turbulent", "robustness turbulent gps latency", m);
}

// Not met yet: at float the figures are at the noise level and grow 3–7× with the noise doubled.
TEST(WorldEstimatorRobustness, DISABLED_FloatWithEachSensorNoiseTwiceTheConfigured) {
  WorldMismatch m = with_gps();
  m.noise_factor = 2.0;
  expect_within_bound("float", "robustness float noise", m);
}

// Stability alone holds for every mismatch, including those above whose bound is not met.
TEST(WorldEstimatorRobustness, StaysStableUnderEveryMismatch) {
  for (const char* scenario : {"turbulent", "float"}) {
    WorldMismatch noise = with_gps(), longer = with_gps(), late = with_gps();
    noise.noise_factor = 2.0;
    longer.train_length_factor = 1.3;
    late.gps_latency_s = 0.5;
    for (const auto& m : {noise, longer, late}) {
      const auto r = run_world_estimator(scenario, fresh_seed("robustness stability"), kDurationS, false, m);
      ASSERT_TRUE(r) << r.error();
      for (double v : {r->el_rms_deg, r->az_rms_deg, r->frame_stability_deg}) {
        EXPECT_TRUE(std::isfinite(v) && v < kStableDeg) << scenario << ": not stable (" << v << "°)";
      }
    }
  }
}

}  // namespace
}  // namespace pointing::eval
