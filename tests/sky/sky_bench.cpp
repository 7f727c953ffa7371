// SKY-11: cost of one full astrometry update (~1 Hz) and one propagated tick (200-500 Hz), and of a
// WMM evaluation. Figures go into daemon/sky/README.md.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "daemon/sky/observed.hpp"
#include "daemon/sky/time_scales.hpp"
#include "daemon/sky/tracker.hpp"
#include "daemon/sky/wmm.hpp"

namespace {

using namespace pointing::sky;

const Site kSite{34.5, -104.2, 36'000.0};
const std::int64_t kT0 = *parse_iso8601_utc("2027-09-10T04:00:00Z");

TargetSpec target_for(int which) {
  switch (which) {
    case 0:
      return TargetSpec::icrs(279.23, 38.78);
    case 1:
      return TargetSpec::of_body(Body::sun);
    case 2:
      return TargetSpec::of_body(Body::moon);
    default:
      return TargetSpec::of_body(Body::jupiter);
  }
}
const char* kNames[] = {"star", "sun", "moon", "jupiter"};

void BM_FullUpdate(benchmark::State& state) {
  Tracker tr;
  (void)tr.set_target(target_for(static_cast<int>(state.range(0))));
  std::int64_t t = kT0;
  for (auto _ : state) {
    auto r = tr.full_update(t, kSite, Weather{});
    benchmark::DoNotOptimize(r);
    t += 1'000'000'000;
  }
  state.SetLabel(kNames[state.range(0)]);
}
BENCHMARK(BM_FullUpdate)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

void BM_PropagateTick(benchmark::State& state) {
  Tracker tr;
  (void)tr.set_target(target_for(static_cast<int>(state.range(0))));
  (void)tr.full_update(kT0, kSite, Weather{});
  std::int64_t t = kT0;
  for (auto _ : state) {
    auto r = tr.propagate(t);
    benchmark::DoNotOptimize(r);
    t += 2'000'000;  // 500 Hz
  }
  state.SetLabel(kNames[state.range(0)]);
}
BENCHMARK(BM_PropagateTick)->DenseRange(0, 3)->Unit(benchmark::kNanosecond);

void BM_WmmField(benchmark::State& state) {
  const char* src = std::getenv("POINTING_SOURCE_DIR");
  auto m = WmmModel::load(std::string(src ? src : ".") + "/daemon/sky/data/WMM2025.COF");
  if (!m) {
    state.SkipWithError("set POINTING_SOURCE_DIR to the repository root");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(m->field(34.5, -104.2, 36'000.0, 2027.7));
}
BENCHMARK(BM_WmmField)->Unit(benchmark::kMicrosecond);

}  // namespace
