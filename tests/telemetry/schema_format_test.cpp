// TLM-1 (versioned self-describing schema), TLM-2 (framing + CRC): unit tests of records, tables,
// CRC, header and frame encoding.
#include <gtest/gtest.h>

#include <cstring>

#include "daemon/telemetry/crc32.hpp"
#include "daemon/telemetry/format.hpp"
#include "daemon/telemetry/reader.hpp"
#include "daemon/telemetry/records.hpp"
#include "daemon/telemetry/schema.hpp"

namespace pointing::telemetry {
namespace {

std::span<const std::byte> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32(bytes_of("123456789")), 0xCBF43926U);
  EXPECT_EQ(crc32(bytes_of("")), 0U);
  const std::string s = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(crc32(bytes_of(s)), 0x414FA339U);
  EXPECT_EQ(crc32_update(crc32(bytes_of(s.substr(0, 10))), bytes_of(s.substr(10))), 0x414FA339U);
}

TEST(Schema, TablesDescribeTheStructsExactly) {
  const auto& schema = builtin_schema();
  ASSERT_EQ(schema.size(), 6U);
  const KindSchema* tick = find_kind(schema, static_cast<std::uint8_t>(RecordKind::tick));
  ASSERT_NE(tick, nullptr);
  EXPECT_EQ(tick->name, "tick");
  EXPECT_EQ(tick->record_size, sizeof(TickRecord));
  const FieldDesc* err = tick->find("err_az_deg");
  ASSERT_NE(err, nullptr);
  EXPECT_EQ(err->offset, offsetof(TickRecord, err_az_deg));
  EXPECT_EQ(err->type, FieldType::f32);
  EXPECT_EQ(err->unit, "deg");
  const KindSchema* imu = find_kind(schema, static_cast<std::uint8_t>(RecordKind::imu));
  ASSERT_NE(imu, nullptr);
  const FieldDesc* gyro = imu->find("gyro_rps");
  ASSERT_NE(gyro, nullptr);
  EXPECT_EQ(gyro->count, 3);
  EXPECT_EQ(gyro->offset, offsetof(ImuRecord, gyro_rps));
  for (const auto& k : schema) {
    // Every kind carries both stamps and the UTC source flag; fields lie inside the struct and do
    // not overlap; nothing is left undescribed except tail padding (< 8 bytes).
    EXPECT_NE(k.find("t_mono_ns"), nullptr) << k.name;
    EXPECT_NE(k.find("utc_ns"), nullptr) << k.name;
    EXPECT_NE(k.find("utc_source"), nullptr) << k.name;
    std::size_t end = 0;
    std::size_t described = 0;
    for (const auto& f : k.fields) {
      EXPECT_GE(f.offset, end) << k.name << "." << f.name;
      end = f.offset + field_type_size(f.type) * f.count;
      described += field_type_size(f.type) * f.count;
    }
    EXPECT_LE(end, k.record_size) << k.name;
    EXPECT_LT(k.record_size - described, 8U) << k.name << " has interior padding";
  }
}

TEST(Records, BuildersCopyTheSampleFields) {
  ImuSample imu;
  imu.t_mono_ns = 123;
  imu.gyro_rps = {0.1, 0.2, 0.3};
  imu.temp_c = 25.0;
  const auto r = make_imu_record(imu, UtcStamp{456, UtcSource::gps});
  EXPECT_EQ(r.t_mono_ns, 123);
  EXPECT_EQ(r.utc_ns, 456);
  EXPECT_EQ(r.utc_source, static_cast<std::uint8_t>(UtcSource::gps));
  EXPECT_EQ(r.gyro_rps[2], 0.3);
  AzServoState s;
  s.round_trip_ns = 777;
  s.error_bits = 0x24;
  const auto sr = make_servo_record(s, {});
  EXPECT_EQ(sr.round_trip_ns, 777);
  EXPECT_EQ(sr.error_bits, 0x24);
  const auto ev = make_event_record(1, {}, EventCode::fault, Severity::error, 5,
                                    "a text that is certainly longer than the forty-six byte field");
  EXPECT_EQ(ev.text.back(), '\0');
  EXPECT_EQ(std::string(ev.text.data()).size(), ev.text.size() - 1);
}

TEST(Format, HeaderRoundTripsAndRejectsDamage) {
  FileHeader h;
  h.run = 7;
  h.part = 3;
  h.start_mono_ns = 42;
  h.start_utc_ns = 1'700'000'000'000'000'000;
  h.boot_id = "0b5f6c1e-1111-2222-3333-444455556666";
  h.kinds = builtin_schema();
  std::vector<std::byte> buf;
  encode_header(h, buf);
  HeaderError e{};
  auto d = decode_header(buf, e);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->size, buf.size());
  EXPECT_EQ(d->header.run, 7U);
  EXPECT_EQ(d->header.part, 3U);
  EXPECT_EQ(d->header.schema_version, kSchemaVersion);
  EXPECT_EQ(d->header.boot_id, h.boot_id);
  ASSERT_EQ(d->header.kinds.size(), h.kinds.size());
  EXPECT_EQ(d->header.kinds[0].fields.size(), h.kinds[0].fields.size());
  EXPECT_EQ(d->header.kinds[0].fields[5].name, h.kinds[0].fields[5].name);

  auto bad = buf;
  bad[buf.size() / 2] ^= std::byte{0x10};
  EXPECT_FALSE(decode_header(bad, e).has_value());
  EXPECT_EQ(e, HeaderError::bad_crc);
  EXPECT_FALSE(decode_header(std::span(buf).first(buf.size() - 1), e).has_value());
  EXPECT_EQ(e, HeaderError::too_short);
}

TEST(Format, FrameCarriesKindSeqPayloadAndCrc) {
  TickRecord t{};
  t.err_az_deg = 1.5f;
  std::vector<std::byte> buf;
  encode_frame(1, 99, std::span(reinterpret_cast<const std::byte*>(&t), sizeof t), buf);
  ASSERT_EQ(buf.size(), sizeof t + kFrameOverhead);
  EXPECT_EQ(buf[0], kFrameMarker0);
  EXPECT_EQ(buf[1], kFrameMarker1);
  std::uint16_t len = 0;
  std::memcpy(&len, &buf[2], 2);
  EXPECT_EQ(len, sizeof t);
  std::uint32_t seq = 0;
  std::memcpy(&seq, &buf[6], 4);
  EXPECT_EQ(seq, 99U);
  std::uint32_t crc = 0;
  std::memcpy(&crc, &buf[buf.size() - 4], 4);
  EXPECT_EQ(crc, crc32(std::span(buf).subspan(2, buf.size() - 6)));
}

// A file written by a future build with an extra tick field still reads, and the new field exports
// by name: readers use the file's tables, never the compiled structs.
TEST(Format, ReaderUsesTheFilesOwnTablesForNewFields) {
  FileHeader h;
  h.kinds = builtin_schema();
  KindSchema& tick = h.kinds[0];
  struct Future {
    TickRecord base;
    double wind_mps;
  } rec{};
  rec.base.err_el_deg = -0.25f;
  rec.wind_mps = 12.5;
  tick.fields.push_back(FieldDesc{"wind_mps", FieldType::f64, 1,
                                  static_cast<std::uint16_t>(offsetof(Future, wind_mps)), "m/s"});
  tick.record_size = sizeof(Future);
  std::vector<std::byte> buf;
  encode_header(h, buf);
  encode_frame(1, 0, std::span(reinterpret_cast<const std::byte*>(&rec), sizeof rec), buf);
  int seen = 0;
  read_log_bytes(
      buf, "future.ptlm",
      [&](const RecordView& r) {
        ASSERT_NE(r.schema, nullptr);
        double v = 0;
        ASSERT_TRUE(read_field_as_double(r.payload, *r.schema->find("wind_mps"), 0, v));
        EXPECT_EQ(v, 12.5);
        ASSERT_TRUE(read_field_as_double(r.payload, *r.schema->find("err_el_deg"), 0, v));
        EXPECT_EQ(v, -0.25);
        ++seen;
      },
      [](const ReadWarning& w) { ADD_FAILURE() << to_string(w); });
  EXPECT_EQ(seen, 1);
}

}  // namespace
}  // namespace pointing::telemetry
