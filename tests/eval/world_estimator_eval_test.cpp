// `pointing-eval world`: the MEKF alone on the bench world's sensors (tests/eval/world_estimator_eval.hpp).
#include "tests/eval/world_estimator_eval.hpp"

#include <gtest/gtest.h>

#include "tests/estimate/test_seed.hpp"

namespace pointing::eval {
namespace {

using estimate_test::fresh_seed;

// On the turbulent ascent the estimator's error is the accelerometer's non-gravity force: the same
// chip given gravity alone points 10–30× better (6 seeds × 120 s: 0.29–0.41° against ~0.014° el).
// If this fails the other way, something other than the pendulum's force limits the estimator.
TEST(WorldEstimator, TurbulentErrorIsThePendulumsForceNotTheGyro) {
  const std::uint64_t seed = fresh_seed("world turbulent");
  const auto sensed = run_world_estimator("turbulent", seed, 60.0, false);
  const auto gravity = run_world_estimator("turbulent", seed, 60.0, true);
  ASSERT_TRUE(sensed) << sensed.error();
  ASSERT_TRUE(gravity) << gravity.error();
  EXPECT_LT(gravity->el_rms_deg, 0.05);
  EXPECT_LT(gravity->az_rms_deg, 0.05);
  EXPECT_GT(sensed->el_rms_deg, 4.0 * gravity->el_rms_deg);
  EXPECT_GT(sensed->frame_stability_deg, 4.0 * gravity->frame_stability_deg);
}

// At float (0.20/0.01/0.01 °/s) there is no swing force: the estimate holds the datasheet level.
TEST(WorldEstimator, FloatEstimateIsWithinAFewHundredthsOfADegree) {
  const auto sensed = run_world_estimator("float", fresh_seed("world float"), 60.0, false);
  ASSERT_TRUE(sensed) << sensed.error();
  EXPECT_LT(sensed->el_rms_deg, 0.05);
  EXPECT_LT(sensed->az_rms_deg, 0.05);
  EXPECT_LT(sensed->frame_stability_deg, 0.08);
}

TEST(WorldEstimator, UnknownScenarioIsNamed) {
  const auto r = run_world_estimator("stratosphere", 1, 60.0, false);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("stratosphere"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace pointing::eval
