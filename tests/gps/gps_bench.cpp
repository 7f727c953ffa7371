// NMEA parse throughput on real captures (gpsd regression logs, tests/data/gps): bytes/s and
// sentences/s through framing + decoding, fed in 64-byte reads like a serial port delivers.
#include <benchmark/benchmark.h>

#include <string>

#include "drivers/gps/nmea_parser.hpp"
#include "tests/gps/capture_util.hpp"

namespace {

using pointing::drivers::gps::NmeaParser;

void parse_capture(benchmark::State& state, const char* name) {
  namespace t = pointing::drivers::gps::test;
  const std::string log = t::capture_payload(t::read_file(t::data_dir() + name + ".log"));
  if (log.empty()) {
    state.SkipWithError("capture not found: set POINTING_SOURCE_DIR");
    return;
  }
  std::uint64_t sentences = 0;
  std::uint64_t reports = 0;
  for (auto _ : state) {
    NmeaParser p;
    for (std::size_t off = 0; off < log.size(); off += 64) {
      p.feed(std::string_view(log).substr(off, 64), 0, [&](const pointing::GpsFix& f) {
        benchmark::DoNotOptimize(f.lat_deg);
        ++reports;
      });
    }
    sentences += p.framer_counters().sentences;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * log.size()));
  state.counters["sentences_per_s"] =
      benchmark::Counter(static_cast<double>(sentences), benchmark::Counter::kIsRate);
  state.counters["reports_per_s"] =
      benchmark::Counter(static_cast<double>(reports), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(parse_capture, et332_sirf3, "et-332");
BENCHMARK_CAPTURE(parse_capture, ublox8, "ublox-8");
BENCHMARK_CAPTURE(parse_capture, sirfstarv, "sirfstarv-nmea");

}  // namespace
