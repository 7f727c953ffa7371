// TLM-6 (torn last record), TLM-7 (corruption: skip, warn with offset, resynchronise), TLM-8 (never
// crashes on any input): the reader against truncated and corrupted files.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "daemon/telemetry/format.hpp"
#include "daemon/telemetry/reader.hpp"
#include "daemon/telemetry/records.hpp"

namespace pointing::telemetry {
namespace {

struct Frame {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::uint32_t seq = 0;
  bool sync = false;
};

// A file like the logger writes: header, mixed records, a sync frame every 100 records.
struct SyntheticLog {
  std::vector<std::byte> bytes;
  std::vector<Frame> frames;
  std::size_t header_size = 0;

  explicit SyntheticLog(int records) {
    FileHeader h;
    h.kinds = builtin_schema();
    encode_header(h, bytes);
    header_size = bytes.size();
    std::uint32_t seq = 0;
    for (int i = 0; i < records; ++i) {
      const std::size_t begin = bytes.size();
      TelemetryRecord r;
      switch (i % 4) {
        case 0: {
          TickRecord t{};
          t.t_mono_ns = i;
          t.tick = static_cast<std::uint64_t>(i);
          r = t;
          break;
        }
        case 1:
          r = make_imu_record(ImuSample{i, {1, 2, 3}, {4, 5, 6}, 20.0}, {});
          break;
        case 2:
          r = make_mag_record(MagSample{i, {7, 8, 9}, MagSensor::ak8975, false}, {});
          break;
        default:
          r = make_event_record(i, {}, EventCode::info, Severity::info, i, "event");
          break;
      }
      std::visit(
          [&](const auto& rec) {
            encode_frame(static_cast<std::uint8_t>(KindOf<std::decay_t<decltype(rec)>>::value), seq,
                         std::span(reinterpret_cast<const std::byte*>(&rec), sizeof rec), bytes);
          },
          r);
      frames.push_back(Frame{begin, bytes.size(), seq++, false});
      if (i % 100 == 99) {
        const std::size_t sb = bytes.size();
        std::array<std::byte, kSyncPayloadSize> p{};
        std::copy(kSyncMagic.begin(), kSyncMagic.end(), p.begin());
        encode_frame(kSyncKind, seq, p, bytes);
        frames.push_back(Frame{sb, bytes.size(), seq, true});
      }
    }
  }
};

struct Result {
  std::vector<std::uint32_t> seqs;
  std::vector<ReadWarning> warnings;
};

Result read(std::span<const std::byte> b) {
  Result res;
  read_log_bytes(
      b, "synthetic.ptlm", [&](const RecordView& r) { res.seqs.push_back(r.seq); },
      [&](const ReadWarning& w) { res.warnings.push_back(w); });
  return res;
}

TEST(ReaderRecovery, IntactFileReadsCompletelyWithoutWarnings) {
  SyntheticLog log(1000);
  const Result r = read(log.bytes);
  EXPECT_EQ(r.seqs.size(), 1000U);
  EXPECT_TRUE(r.warnings.empty());
  for (std::size_t i = 0; i < r.seqs.size(); ++i) ASSERT_EQ(r.seqs[i], i);
}

TEST(ReaderRecovery, TruncationAtAnyByteKeepsEveryWholeRecordBeforeTheCut) {
  SyntheticLog log(2000);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::size_t> cut_at(0, log.bytes.size());
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t cut = trial == 0 ? log.bytes.size() - 1 : cut_at(rng);
    std::size_t expected = 0;
    bool at_boundary = cut <= log.header_size;
    for (const auto& f : log.frames) {
      if (f.end <= cut && !f.sync) ++expected;
      if (f.end == cut) at_boundary = true;
    }
    const Result r = read(std::span(log.bytes).first(cut));
    ASSERT_EQ(r.seqs.size(), expected) << "cut at " << cut;
    for (std::size_t i = 0; i < r.seqs.size(); ++i) ASSERT_EQ(r.seqs[i], i) << "cut at " << cut;
    if (!at_boundary) {
      ASSERT_FALSE(r.warnings.empty()) << "a torn record must be reported, cut at " << cut;
      if (cut > log.header_size) {
        // The warning names the offset where the torn frame starts.
        const auto torn =
            std::find_if(log.frames.begin(), log.frames.end(), [&](const Frame& f) { return f.end > cut; });
        EXPECT_EQ(r.warnings.back().offset, torn->begin) << "cut at " << cut;
        EXPECT_NE(r.warnings.back().message.find("torn"), std::string::npos);
      }
    }
  }
}

TEST(ReaderRecovery, CorruptBytesLoseOnlyTheFramesTheyHit) {
  SyntheticLog log(2000);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::size_t> where(log.header_size, log.bytes.size() - 1);
  std::uniform_int_distribution<int> how_many(1, 8);
  std::uniform_int_distribution<int> value(1, 255);
  for (int trial = 0; trial < 200; ++trial) {
    auto bytes = log.bytes;
    std::set<std::size_t> hit;
    const int n = how_many(rng);
    for (int i = 0; i < n; ++i) {
      const std::size_t at = where(rng);
      bytes[at] ^= static_cast<std::byte>(value(rng));  // never a no-op
      hit.insert(at);
    }
    std::vector<std::uint32_t> expected;
    for (const auto& f : log.frames) {
      const bool damaged = hit.lower_bound(f.begin) != hit.end() && *hit.lower_bound(f.begin) < f.end;
      if (!damaged && !f.sync) expected.push_back(f.seq);
    }
    const Result r = read(bytes);
    ASSERT_EQ(r.seqs, expected) << "trial " << trial;
    ASSERT_FALSE(r.warnings.empty());
    for (const auto& w : r.warnings) {
      // Every warning points at a damaged frame's first byte.
      const bool at_frame = std::any_of(log.frames.begin(), log.frames.end(), [&](const Frame& f) {
        return f.begin == w.offset && hit.lower_bound(f.begin) != hit.end() &&
               *hit.lower_bound(f.begin) < f.end;
      });
      EXPECT_TRUE(at_frame) << to_string(w);
    }
  }
}

TEST(ReaderRecovery, DamagedHeaderFallsBackToTheBuiltInTables) {
  SyntheticLog log(300);
  auto bytes = log.bytes;
  bytes[20] ^= std::byte{0xFF};  // inside the fixed header: CRC fails
  const Result r = read(bytes);
  EXPECT_EQ(r.seqs.size(), 300U);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_EQ(r.warnings.front().offset, 0U);
  EXPECT_NE(r.warnings.front().message.find("header"), std::string::npos);
}

TEST(ReaderRecovery, ArbitraryBytesNeverCrash) {
  SyntheticLog log(200);
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::byte> b(rng() % 4096);
    for (auto& x : b) x = static_cast<std::byte>(rng());
    if (trial % 3 == 0) {  // garbage behind a valid header, with some real frames spliced in
      b.insert(b.begin(), log.bytes.begin(),
               log.bytes.begin() + static_cast<std::ptrdiff_t>(log.header_size + 500));
    }
    if (trial % 5 == 0 && b.size() > 4) {  // a marker followed by a huge length
      b[b.size() / 2] = kFrameMarker0;
      b[b.size() / 2 + 1] = kFrameMarker1;
    }
    (void)read(b);
  }
  SUCCEED();
}

TEST(ReaderRecovery, MissingFileIsAWarningNotACrash) {
  std::vector<ReadWarning> warnings;
  const auto s =
      read_log_files({"/nonexistent/x.ptlm"}, nullptr, [&](const ReadWarning& w) { warnings.push_back(w); });
  EXPECT_EQ(s.records, 0U);
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_EQ(warnings[0].file, "/nonexistent/x.ptlm");
}

TEST(ReaderRecovery, DirectoryIsAWarningNamingItNotABadAlloc) {
  std::vector<ReadWarning> warnings;
  const auto s = read_log_files({"/tmp"}, nullptr, [&](const ReadWarning& w) { warnings.push_back(w); });
  EXPECT_EQ(s.records, 0U);
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_EQ(warnings[0].file, "/tmp");
  EXPECT_NE(warnings[0].message.find("is a directory"), std::string::npos) << warnings[0].message;
}

}  // namespace
}  // namespace pointing::telemetry
