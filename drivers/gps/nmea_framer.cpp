#include "drivers/gps/nmea_framer.hpp"

#include <algorithm>

namespace pointing::drivers::gps {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;  // gpsd accepts lower case; so do we
  return -1;
}

}  // namespace

std::uint8_t nmea_checksum(std::string_view body) {
  std::uint8_t sum = 0;
  for (char c : body) sum ^= static_cast<std::uint8_t>(c);
  return sum;
}

NmeaFramer::NmeaFramer(NmeaFramerConfig config) : config_(config) {
  // The buffer holds '$' .. last checksum digit; <CR><LF> are not stored but count toward the
  // limits, as in the standard's 82.
  config_.hard_max_chars = std::min(config_.hard_max_chars, buf_.size());
}

std::optional<NmeaSentence> NmeaFramer::push(char byte, std::int64_t t_mono_ns) {
  if (byte == '$') {
    if (in_sentence_ && !dropping_) ++counters_.truncated;
    in_sentence_ = true;
    dropping_ = false;
    len_ = 0;
    buf_[len_++] = byte;
    t_start_ns_ = t_mono_ns;
    return std::nullopt;
  }
  if (!in_sentence_) {
    if (byte != '\r' && byte != '\n') ++counters_.garbage_bytes;
    return std::nullopt;
  }
  if (byte == '\r' || byte == '\n') {  // CR LF, LF alone or CR alone all end a sentence
    in_sentence_ = false;
    if (dropping_) {
      dropping_ = false;
      return std::nullopt;
    }
    return finish();
  }
  if (dropping_) return std::nullopt;
  const auto u = static_cast<unsigned char>(byte);
  if (u < 0x20 || u > 0x7e) {
    ++counters_.bad_char;
    dropping_ = true;
    return std::nullopt;
  }
  if (len_ + 2 >= config_.hard_max_chars) {  // +2: the <CR><LF> still to come
    ++counters_.too_long;
    dropping_ = true;
    return std::nullopt;
  }
  buf_[len_++] = byte;
  return std::nullopt;
}

std::optional<NmeaSentence> NmeaFramer::finish() {
  const std::string_view text(buf_.data(), len_);  // "$....*hh"
  if (len_ + 2 > config_.standard_max_chars) ++counters_.over_standard;
  NmeaSentence s;
  s.t_first_byte_mono_ns = t_start_ns_;
  const std::size_t star = text.rfind('*');
  if (star == std::string_view::npos) {
    if (!config_.accept_missing_checksum) {
      ++counters_.missing_checksum;
      return std::nullopt;
    }
    s.body = text.substr(1);
  } else {
    if (star + 3 != text.size()) {  // exactly two checksum digits, nothing after them
      ++counters_.bad_checksum;
      return std::nullopt;
    }
    const int hi = hex_value(text[star + 1]);
    const int lo = hex_value(text[star + 2]);
    s.body = text.substr(1, star - 1);
    if (hi < 0 || lo < 0 || nmea_checksum(s.body) != hi * 16 + lo) {
      ++counters_.bad_checksum;
      return std::nullopt;
    }
    s.checksum_present = true;
  }
  ++counters_.sentences;
  return s;
}

}  // namespace pointing::drivers::gps
