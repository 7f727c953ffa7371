// GPS-12: the parser survives arbitrary bytes (the plain-test twin of tests/fuzz/nmea), and
// every framed sentence lands in exactly one decode counter.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "drivers/gps/nmea_parser.hpp"
#include "tests/gps/nmea_test_util.hpp"

namespace pointing::drivers::gps {
namespace {

std::uint64_t decoded_total(const NmeaDecodeCounters& c) {
  return c.gga + c.rmc + c.gsa + c.gsv + c.vtg + c.zda + c.unknown_sentence + c.bad_field;
}

TEST(NmeaRandom, HundredThousandRandomBuffers) {
  std::mt19937_64 rng(20260621);
  // Half the bytes from NMEA's alphabet, so sentences frame and reach the field decoders.
  const std::string alphabet = "$$GPGNGGARMCGSAGSVVTGZDA,,,,,.*0123456789ABCDEFNSEWAVMT\r\n-";
  const std::vector<std::string> seeds = {
      test::sentence("GPGGA,153347.000,3940.6986,N,07544.9356,W,1,09,1.3,75.2,M,-33.8,M,,0000"),
      test::sentence("GPRMC,153347.000,A,3940.6986,N,07544.9356,W,0.12,87.21,230410,,"),
      test::sentence("GPGSA,A,3,26,15,21,27,24,09,18,05,29,,,,1.9,1.3,1.4"),
      test::sentence("GPGSV,3,1,12,20,00,000,,10,00,000,,31,00,000,,27,00,000,"),
      test::sentence("GPZDA,153347.000,23,04,2010,,"),
      test::sentence("GPVTG,87.21,T,,M,0.12,N,0.2,K")};
  NmeaParser p;
  std::uint64_t reports = 0;
  std::string buf;
  for (int i = 0; i < 100'000; ++i) {
    buf.clear();
    const std::size_t len = rng() % 160;
    for (std::size_t k = 0; k < len; ++k) {
      const auto r = rng();
      buf.push_back((r & 1) != 0 ? alphabet[(r >> 8) % alphabet.size()] : static_cast<char>(r >> 16));
    }
    if (i % 4 == 0) {  // a valid sentence with one byte flipped somewhere
      std::string s = seeds[rng() % seeds.size()];
      s[rng() % s.size()] = alphabet[rng() % alphabet.size()];
      buf.insert(rng() % (buf.size() + 1), s);
    }
    p.feed(buf, i, [&](const GpsFix& f) {
      ++reports;
      ASSERT_GE(f.lat_deg, -90.0);
      ASSERT_LE(f.lat_deg, 90.0);
      ASSERT_GE(f.lon_deg, -180.0);
      ASSERT_LE(f.lon_deg, 180.0);
    });
  }
  const auto& fr = p.framer_counters();
  EXPECT_EQ(fr.sentences, decoded_total(p.decode_counters()));
  EXPECT_GT(fr.sentences, 1000u) << "the generator must reach the decoders";
  EXPECT_GT(fr.bad_checksum, 1000u);
  EXPECT_GT(reports, 100u);
  // Still decodes a clean sentence afterwards.
  std::uint64_t after = 0;
  p.feed(seeds[1], 0, [&](const GpsFix& f) { after += f.position_valid ? 1 : 0; });
  EXPECT_EQ(after, 1u);
}

}  // namespace
}  // namespace pointing::drivers::gps
