// TLM-13 (export by field name to CSV / JSON Lines, UTC range) and TLM-14 (time parser).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "daemon/telemetry/export.hpp"
#include "daemon/telemetry/format.hpp"
#include "daemon/telemetry/records.hpp"
#include "tests/telemetry/test_util.hpp"

namespace pointing::telemetry {
namespace {

constexpr std::int64_t kSec = 1'000'000'000;
constexpr std::int64_t kUtc0 = 1'780'272'000 * kSec;  // 2026-06-01T00:00:00Z

// Writes a file: ticks at utc0 + i s (i = 0..9), an IMU sample, one event, a torn last frame.
std::string write_fixture(const std::string& dir) {
  std::vector<std::byte> b;
  FileHeader h;
  h.kinds = builtin_schema();
  encode_header(h, b);
  auto put = [&](const auto& rec, std::uint32_t seq) {
    encode_frame(static_cast<std::uint8_t>(KindOf<std::decay_t<decltype(rec)>>::value), seq,
                 std::span(reinterpret_cast<const std::byte*>(&rec), sizeof rec), b);
  };
  std::uint32_t seq = 0;
  for (int i = 0; i < 10; ++i) {
    TickRecord t{};
    t.t_mono_ns = 1000 + i;
    t.utc_ns = kUtc0 + i * kSec;
    t.utc_source = static_cast<std::uint8_t>(UtcSource::gps);
    t.err_az_deg = 0.5f * static_cast<float>(i);
    t.tick = static_cast<std::uint64_t>(i);
    put(t, seq++);
  }
  put(make_imu_record(ImuSample{5, {1.5, -2.0, -9.81}, {0, 0, 0}, 20}, {kUtc0, UtcSource::gps}), seq++);
  put(make_event_record(7, {}, EventCode::fault, Severity::error, 3, "servo, \"timeout\""), seq++);
  TickRecord torn{};
  put(torn, seq++);
  b.resize(b.size() - 5);
  const std::string path = dir + "/tlm_000000_0000.ptlm";
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  return path;
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(LogExport, CsvSelectsFieldsByNameAndWarnsAboutTheTornTail) {
  test::ScratchDir d;
  const auto path = write_fixture(d.path());
  std::ostringstream out, err;
  EXPECT_EQ(run_log_export({path}, ExportFormat::csv, {"utc_ns", "tick.err_az_deg", "tick"}, std::nullopt,
                           std::nullopt, out, err),
            0);
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 11U);  // header + the 10 intact ticks (other kinds lack the selected fields)
  EXPECT_EQ(l[0], "kind,seq,utc_ns,tick.err_az_deg,tick");
  EXPECT_EQ(l[3], "tick,2,1780272002000000000,1,2");
  EXPECT_NE(err.str().find(path + ": offset "), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("torn"), std::string::npos);
}

TEST(LogExport, CsvExpandsArraysAndQuotesText) {
  test::ScratchDir d;
  const auto path = write_fixture(d.path());
  std::ostringstream out, err;
  ASSERT_EQ(
      run_log_export({path}, ExportFormat::csv, {"accel_mps2", "text"}, std::nullopt, std::nullopt, out, err),
      0);
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 3U);
  EXPECT_EQ(l[0], "kind,seq,accel_mps2[0],accel_mps2[1],accel_mps2[2],text");
  EXPECT_EQ(l[1], "imu,10,1.5,-2,-9.81,");
  EXPECT_EQ(l[2], "event,11,,,,\"servo, \"\"timeout\"\"\"");
}

TEST(LogExport, JsonLinesWithUtcRange) {
  test::ScratchDir d;
  const auto path = write_fixture(d.path());
  std::ostringstream out, err;
  ASSERT_EQ(run_log_export({path}, ExportFormat::json, {"tick.err_az_deg", "imu.accel_mps2"},
                           kUtc0 + 3 * kSec, kUtc0 + 5 * kSec, out, err),
            0);
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 3U);  // ticks 3, 4, 5; the IMU sample is at utc0, outside the range
  const auto j = nlohmann::json::parse(l[1]);
  EXPECT_EQ(j["kind"], "tick");
  EXPECT_EQ(j["seq"], 4);
  EXPECT_DOUBLE_EQ(j["tick.err_az_deg"].get<double>(), 2.0);
}

TEST(LogExport, AllFieldsByDefaultAndErrorsForUnknownFieldsOrFiles) {
  test::ScratchDir d;
  const auto path = write_fixture(d.path());
  std::ostringstream out, err;
  ASSERT_EQ(run_log_export({path}, ExportFormat::json, {}, std::nullopt, std::nullopt, out, err), 0);
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 12U);
  const auto imu = nlohmann::json::parse(l[10]);
  EXPECT_EQ(imu["imu.accel_mps2"].size(), 3U);
  EXPECT_EQ(imu["t_mono_ns"], 5);
  EXPECT_EQ(nlohmann::json::parse(l[11])["event.text"], "servo, \"timeout\"");
  std::ostringstream o2, e2;
  EXPECT_EQ(run_log_export({path}, ExportFormat::csv, {"no_such_field"}, std::nullopt, std::nullopt, o2, e2),
            2);
  EXPECT_NE(e2.str().find("no_such_field"), std::string::npos);
  std::ostringstream o3, e3;
  EXPECT_EQ(run_log_export({path, d.path() + "/missing.ptlm"}, ExportFormat::csv, {"tick"}, std::nullopt,
                           std::nullopt, o3, e3),
            1);
  EXPECT_EQ(lines(o3.str()).size(), 11U);  // the readable file still exported
}

TEST(ParseUtcTime, AcceptsUnixSecondsAndIso8601) {
  EXPECT_EQ(parse_utc_time("0"), 0);
  EXPECT_EQ(parse_utc_time("1780272000"), kUtc0);
  EXPECT_EQ(parse_utc_time("1780272000.25"), kUtc0 + kSec / 4);
  EXPECT_EQ(parse_utc_time("2026-06-01"), kUtc0);
  EXPECT_EQ(parse_utc_time("2026-06-01T00:00:00Z"), kUtc0);
  EXPECT_EQ(parse_utc_time("2026-06-01 00:00:01.5"), kUtc0 + kSec + kSec / 2);
  EXPECT_EQ(parse_utc_time("2026-06-01T02:00:00+02:00"), kUtc0);
  EXPECT_EQ(parse_utc_time("2026-05-31T23:30:00-00:30"), kUtc0);
  EXPECT_EQ(parse_utc_time("2026-06-01T00:00Z"), kUtc0);
  EXPECT_EQ(parse_utc_time("1970-01-01T00:00:00Z"), 0);
  EXPECT_EQ(parse_utc_time("2000-02-29T12:00:00Z"), 951'825'600 * kSec);
}

TEST(ParseUtcTime, RejectsMalformedText) {
  for (const char* bad :
       {"", "abc", "2026-13-01", "2026-02-30", "2026-06-01T25:00:00Z", "2026-06-01T00:00:00X",
        "2026-06-01T00:00:00+2", "12.", "1.2.3", "2026/06/01", "2026-06-01T00:00:00Zjunk"}) {
    EXPECT_FALSE(parse_utc_time(bad).has_value()) << bad;
  }
}

}  // namespace
}  // namespace pointing::telemetry
