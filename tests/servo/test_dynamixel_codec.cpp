// Dynamixel packet codecs against the e-Manual's byte vectors, stuffing and resync (SRV-1..SRV-4).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "drivers/servo/dynamixel/instructions.hpp"
#include "drivers/servo/dynamixel/protocol1.hpp"
#include "drivers/servo/dynamixel/protocol2.hpp"
#include "drivers/servo/dynamixel/status_errors.hpp"

namespace dxl = pointing::drivers::dynamixel;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes bytes(const dxl::PacketBuffer& p) {
  return Bytes(p.bytes.begin(), p.bytes.begin() + static_cast<long>(p.size));
}

template <typename Decoder>
std::vector<dxl::StatusPacket> feed(Decoder& d, const Bytes& in) {
  std::vector<dxl::StatusPacket> out;
  dxl::StatusPacket p;
  for (auto b : in) {
    d.push(b);
    while (d.pop(p)) {
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace

// SRV-1: Protocol 1.0 instruction vectors from the e-Manual (HARDWARE.md §5.1).
TEST(Protocol1, EmanualInstructionVectors) {
  dxl::PacketBuffer p;
  ASSERT_TRUE(dxl::build_ping(dxl::Protocol::v1, 1, p));
  EXPECT_EQ(bytes(p), (Bytes{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB}));
  ASSERT_TRUE(dxl::build_read(dxl::Protocol::v1, 1, 0x2B, 1, p));
  EXPECT_EQ(bytes(p), (Bytes{0xFF, 0xFF, 0x01, 0x04, 0x02, 0x2B, 0x01, 0xCC}));
  const std::uint8_t data[] = {0x64, 0xAA};
  ASSERT_TRUE(dxl::build_write(dxl::Protocol::v1, 1, 0x0C, data, p));
  EXPECT_EQ(bytes(p), (Bytes{0xFF, 0xFF, 0x01, 0x05, 0x03, 0x0C, 0x64, 0xAA, 0xDC}));
}

// SRV-1: e-Manual SYNC_WRITE example: goal position + speed to IDs 0..3 (checksum 0x12).
TEST(Protocol1, EmanualSyncWriteVector) {
  const std::uint8_t d0[] = {0x10, 0x00, 0x50, 0x01}, d1[] = {0x20, 0x02, 0x60, 0x03},
                     d2[] = {0x30, 0x00, 0x70, 0x01}, d3[] = {0x20, 0x02, 0x80, 0x03};
  const dxl::SyncWriteEntry e[] = {{0, d0}, {1, d1}, {2, d2}, {3, d3}};
  dxl::PacketBuffer p;
  ASSERT_TRUE(dxl::build_sync_write(dxl::Protocol::v1, 0x1E, 4, e, p));
  EXPECT_EQ(bytes(p),
            (Bytes{0xFF, 0xFF, 0xFE, 0x18, 0x83, 0x1E, 0x04, 0x00, 0x10, 0x00, 0x50, 0x01, 0x01, 0x20,
                   0x02, 0x60, 0x03, 0x02, 0x30, 0x00, 0x70, 0x01, 0x03, 0x20, 0x02, 0x80, 0x03, 0x12}));
}

TEST(Protocol1, BulkReadLayoutIsLengthIdAddress) {
  const dxl::BulkReadEntry e[] = {{1, 0x1E, 2}, {2, 0x24, 8}};
  dxl::PacketBuffer p;
  ASSERT_TRUE(dxl::build_bulk_read(dxl::Protocol::v1, e, p));
  const Bytes b = bytes(p);
  ASSERT_EQ(b.size(), 6U + 7U);
  EXPECT_EQ(b[2], 0xFE);
  EXPECT_EQ(b[3], 9);  // 3n + 3
  EXPECT_EQ(b[4], 0x92);
  EXPECT_EQ((Bytes(b.begin() + 5, b.end() - 1)), (Bytes{0x00, 2, 1, 0x1E, 8, 2, 0x24}));
  EXPECT_EQ(b.back(), dxl::v1::checksum({b.data() + 2, b.size() - 3}));
}

TEST(Protocol1, RejectsUnrepresentableRequests) {
  dxl::PacketBuffer p;
  EXPECT_FALSE(dxl::build_read(dxl::Protocol::v1, 1, 300, 1, p));  // 8-bit address
  EXPECT_FALSE(dxl::build_read(dxl::Protocol::v1, 1, 0, 0, p));
  std::vector<std::uint8_t> big(300, 0);
  EXPECT_FALSE(dxl::build_write(dxl::Protocol::v1, 1, 0, big, p));
  EXPECT_EQ(p.size, 0U);
}

// SRV-2: status decoding, including the e-Manual PING reply.
TEST(Protocol1, DecodesEmanualPingReply) {
  dxl::v1::Decoder d;
  const auto got = feed(d, {0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC});
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 1);
  EXPECT_EQ(got[0].error, 0);
  EXPECT_EQ(got[0].n_params, 0U);
}

// SRV-4: garbage, a corrupted frame and a frame hidden behind a false header are survived.
TEST(Protocol1, ResynchronisesAfterGarbageAndBadChecksum) {
  dxl::PacketBuffer good;
  const std::uint8_t params[] = {0x00, 0x08, 0x10, 0x00};
  ASSERT_TRUE(dxl::v1::encode(3, 0x00, params, good));
  Bytes stream = {0x12, 0xFF, 0x00, 0xFF, 0xFF, 0xFF};  // noise, a lone FF, FF FF FF
  Bytes bad = bytes(good);
  bad.back() ^= 0x01;
  stream.insert(stream.end(), bad.begin(), bad.end());
  // A false header whose LENGTH swallows the real packet that follows.
  stream.insert(stream.end(), {0xFF, 0xFF, 0x05, 0x20});
  const Bytes g = bytes(good);
  stream.insert(stream.end(), g.begin(), g.end());
  stream.insert(stream.end(), 40, 0x00);
  dxl::v1::Decoder d;
  const auto got = feed(d, stream);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 3);
  EXPECT_EQ((Bytes(got[0].params.begin(), got[0].params.begin() + 4)), (Bytes{0x00, 0x08, 0x10, 0x00}));
  EXPECT_GE(d.stats().checksum_errors, 1U);
  EXPECT_GT(d.stats().bytes_discarded, 6U);
}

TEST(Protocol1, RejectsErrorByteWithBit7) {
  dxl::PacketBuffer p;
  ASSERT_TRUE(dxl::v1::encode(1, 0x80, {}, p));
  dxl::v1::Decoder d;
  EXPECT_TRUE(feed(d, bytes(p)).empty());
  EXPECT_EQ(d.stats().malformed, 1U);
}

// SRV-1: Protocol 2.0 CRC-16 against the e-Manual examples (HARDWARE.md §5.3).
TEST(Protocol2, CrcMatchesEmanualVectors) {
  const Bytes ping = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01};
  EXPECT_EQ(dxl::v2::crc16(ping), 0x4E19);
  const Bytes status = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26};
  EXPECT_EQ(dxl::v2::crc16(status), 0x5D65);
  dxl::PacketBuffer p;
  ASSERT_TRUE(dxl::build_ping(dxl::Protocol::v2, 1, p));
  EXPECT_EQ(bytes(p), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E}));
  // e-Manual READ example: ID 1, address 132 (Present Position), 4 bytes.
  ASSERT_TRUE(dxl::build_read(dxl::Protocol::v2, 1, 132, 4, p));
  EXPECT_EQ(bytes(p),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00, 0x1D, 0x15}));
}

TEST(Protocol2, DecodesEmanualPingStatus) {
  dxl::v2::Decoder d;
  const auto got =
      feed(d, {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x65, 0x5D});
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 1);
  EXPECT_EQ(got[0].error, 0);
  ASSERT_EQ(got[0].n_params, 3U);
  EXPECT_EQ(dxl::le16(got[0].param_span(), 0), 1030);  // model 0x0406 (XM430 in the e-Manual)
  EXPECT_EQ(got[0].params[2], 0x26);
}

// SRV-3: byte stuffing FF FF FD -> FF FF FD FD, LENGTH counted after stuffing, round trip.
TEST(Protocol2, StuffingInsertsFdAndRoundTrips) {
  const std::uint8_t params[] = {0x00, 0xFF, 0xFF, 0xFD, 0x10};
  dxl::PacketBuffer p;
  ASSERT_TRUE(dxl::v2::encode_status(7, 0x00, params, p));
  const Bytes b = bytes(p);
  // body = 55 00 | 00 FF FF FD FD 10 ; LENGTH = 8 + 2
  EXPECT_EQ((Bytes(b.begin() + 7, b.end() - 2)), (Bytes{0x55, 0x00, 0x00, 0xFF, 0xFF, 0xFD, 0xFD, 0x10}));
  EXPECT_EQ(b[5], 10);
  dxl::v2::Decoder d;
  const auto got = feed(d, b);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ((Bytes(got[0].params.begin(), got[0].params.begin() + static_cast<long>(got[0].n_params))),
            (Bytes(params, params + 5)));
}

TEST(Protocol2, StuffingEdgeCases) {
  const std::vector<Bytes> cases = {{0xFF, 0xFF, 0xFD, 0xFD},
                                    {0xFF, 0xFF, 0xFF, 0xFD},
                                    {0xFF, 0xFF, 0xFD, 0xFF, 0xFF, 0xFD},
                                    {0xFD, 0xFD, 0xFD},
                                    {0xFF, 0xFF},
                                    {0xFF, 0xFF, 0xFD, 0xFD, 0xFD, 0xFF, 0xFF, 0xFD, 0xFD}};
  for (const auto& c : cases) {
    std::uint8_t st[64], un[64];
    const std::size_t n = dxl::v2::stuff(c, st);
    ASSERT_GT(n, 0U);
    const std::size_t m = dxl::v2::unstuff({st, n}, un);
    EXPECT_EQ(Bytes(un, un + m), c);
  }
  std::uint8_t st[16];
  EXPECT_EQ(dxl::v2::stuff(Bytes{0xFF, 0xFF, 0xFD}, st), 4U);
}

TEST(Protocol2, InstructionLayouts) {
  dxl::PacketBuffer p;
  const std::uint8_t goal[] = {0x00, 0x02, 0x00, 0x00};
  ASSERT_TRUE(dxl::build_write(dxl::Protocol::v2, 1, 116, goal, p));
  Bytes b = bytes(p);
  EXPECT_EQ((Bytes(b.begin() + 4, b.end() - 2)),
            (Bytes{0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x02, 0x00, 0x00}));
  const std::uint8_t ids[] = {1, 2};
  ASSERT_TRUE(dxl::build_sync_read(132, 4, ids, p));
  b = bytes(p);
  EXPECT_EQ((Bytes(b.begin() + 4, b.end() - 2)),
            (Bytes{0xFE, 0x09, 0x00, 0x82, 0x84, 0x00, 0x04, 0x00, 0x01, 0x02}));
  const dxl::BulkReadEntry e[] = {{1, 132, 4}};
  ASSERT_TRUE(dxl::build_bulk_read(dxl::Protocol::v2, e, p));
  b = bytes(p);
  EXPECT_EQ((Bytes(b.begin() + 7, b.end() - 2)), (Bytes{0x92, 0x01, 0x84, 0x00, 0x04, 0x00}));
  EXPECT_EQ(dxl::v2::crc16({p.bytes.data(), p.size - 2}), dxl::le16(p.span(), p.size - 2));
}

TEST(Protocol2, ResynchronisesAndSkipsInstructionFrames) {
  dxl::PacketBuffer ping, good;
  ASSERT_TRUE(dxl::build_ping(dxl::Protocol::v2, 1, ping));  // an echoed instruction: not a status
  const std::uint8_t params[] = {0x11, 0x22};
  ASSERT_TRUE(dxl::v2::encode_status(1, 0x84, params, good));
  Bytes stream = {0xFD, 0x00, 0xFF, 0xFF, 0xFD};
  Bytes pb = bytes(ping), gb = bytes(good), bad = gb;
  bad.at(8) ^= 0x40;
  stream.insert(stream.end(), pb.begin(), pb.end());
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), gb.begin(), gb.end());
  dxl::v2::Decoder d;
  const auto got = feed(d, stream);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].error, 0x84);
  EXPECT_EQ(got[0].n_params, 2U);
  EXPECT_GE(d.stats().checksum_errors, 1U);
  EXPECT_GE(d.stats().malformed, 1U);
}

// SRV-4: randomized round trips through both codecs with garbage between packets.
TEST(Codecs, RandomRoundTripsWithGarbage) {
  std::mt19937 rng(1234);
  for (int proto = 1; proto <= 2; ++proto) {
    Bytes stream;
    std::vector<Bytes> sent;
    for (int i = 0; i < 300; ++i) {
      Bytes params(rng() % 40);
      for (auto& x : params) {
        const unsigned r = rng() % 4;
        x = r == 0 ? 0xFF : r == 1 ? 0xFD : static_cast<std::uint8_t>(rng());
      }
      dxl::PacketBuffer p;
      const auto err = static_cast<std::uint8_t>(rng() % 0x80);
      ASSERT_TRUE(proto == 1 ? dxl::v1::encode(5, err, params, p)
                             : dxl::v2::encode_status(5, err, params, p));
      const Bytes b = bytes(p);
      stream.insert(stream.end(), b.begin(), b.end());
      sent.push_back(params);
      // Garbage without 0xFF cannot form a header, so every packet must survive it.
      for (unsigned g = rng() % 6; g > 0; --g) {
        stream.push_back(static_cast<std::uint8_t>(rng() % 0xF0));
      }
    }
    std::vector<dxl::StatusPacket> got;
    if (proto == 1) {
      dxl::v1::Decoder d;
      got = feed(d, stream);
    } else {
      dxl::v2::Decoder d;
      got = feed(d, stream);
    }
    ASSERT_EQ(got.size(), sent.size()) << "protocol " << proto;
    for (std::size_t i = 0; i < sent.size(); ++i) {
      EXPECT_EQ(Bytes(got[i].params.begin(), got[i].params.begin() + static_cast<long>(got[i].n_params)),
                sent[i]);
    }
  }
}

// SRV-5: every error bit / number reported by name.
TEST(StatusErrors, EveryBitHasItsName) {
  const char* names[] = {"input voltage", "angle limit", "overheating", "range",
                         "checksum",      "overload",    "instruction"};
  for (int bit = 0; bit < 7; ++bit) {
    EXPECT_EQ(dxl::describe_status_error(dxl::Protocol::v1, static_cast<std::uint8_t>(1U << bit)),
              names[bit]);
  }
  EXPECT_EQ(dxl::describe_status_error(dxl::Protocol::v1, 0x24), "overheating|overload");
  EXPECT_EQ(dxl::describe_status_error(dxl::Protocol::v1, 0), "none");
  const char* v2names[] = {"result fail",       "instruction error", "CRC error",   "data range error",
                           "data length error", "data limit error",  "access error"};
  for (std::uint8_t n = 1; n <= 7; ++n) {
    EXPECT_EQ(dxl::describe_status_error(dxl::Protocol::v2, n), v2names[n - 1]);
  }
  EXPECT_EQ(dxl::describe_status_error(dxl::Protocol::v2, 0x80), "alert");
  EXPECT_EQ(dxl::describe_status_error(dxl::Protocol::v2, 0x84), "data range error, alert");
  EXPECT_TRUE(dxl::status_rejects_instruction(dxl::Protocol::v1, 0x10));
  EXPECT_FALSE(dxl::status_rejects_instruction(dxl::Protocol::v1, 0x24));  // hardware condition only
  EXPECT_FALSE(dxl::status_rejects_instruction(dxl::Protocol::v2, 0x80));
  EXPECT_TRUE(dxl::status_rejects_instruction(dxl::Protocol::v2, 0x87));
}
