#include "drivers/servo/dynamixel/protocol2.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace pointing::drivers::dynamixel::v2 {

namespace {

// Table for the MSB-first CRC-16 with polynomial 0x8005 (x^16 + x^15 + x^2 + 1), HARDWARE.md §5.3.
constexpr std::array<std::uint16_t, 256> make_crc_table() {
  std::array<std::uint16_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned crc = i << 8;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000U) != 0 ? (crc << 1) ^ 0x8005U : crc << 1;
    }
    t[i] = static_cast<std::uint16_t>(crc & 0xFFFFU);
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();

// Tracks the last three output bytes since the last stuffing decision, to spot FF FF FD.
struct TripleWindow {
  std::uint8_t a = 0, b = 0, c = 0;
  int n = 0;
  void push(std::uint8_t x) noexcept {
    a = b;
    b = c;
    c = x;
    n = std::min(n + 1, 3);
  }
  bool is_ff_ff_fd() const noexcept { return n == 3 && a == 0xFF && b == 0xFF && c == 0xFD; }
  void clear() noexcept { n = 0; }
};

}  // namespace

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) noexcept {
  for (std::uint8_t byte : bytes) {
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrcTable[((crc >> 8) ^ byte) & 0xFFU]);
  }
  return crc;
}

std::size_t stuff(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) noexcept {
  std::size_t n = 0;
  TripleWindow w;
  for (std::uint8_t byte : in) {
    if (n >= out.size()) {
      return 0;
    }
    out[n++] = byte;
    w.push(byte);
    if (w.is_ff_ff_fd()) {
      if (n >= out.size()) {
        return 0;
      }
      out[n++] = 0xFD;
      w.clear();  // the inserted FD never starts a new pattern
    }
  }
  return n;
}

std::size_t unstuff(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) noexcept {
  std::size_t n = 0;
  TripleWindow w;
  for (std::size_t i = 0; i < in.size() && n < out.size(); ++i) {
    out[n++] = in[i];
    w.push(in[i]);
    if (w.is_ff_ff_fd() && i + 1 < in.size() && in[i + 1] == 0xFD) {
      ++i;  // drop the stuffed FD
      w.clear();
    }
  }
  return n;
}

bool encode(std::uint8_t id, std::uint8_t instruction, std::span<const std::uint8_t> params,
            PacketBuffer& out) noexcept {
  out.size = 0;
  // Unstuffed INST + params, then stuffed straight into place after the header.
  std::array<std::uint8_t, kMaxPacketBytes> body{};
  if (params.size() + 1 > body.size()) {
    return false;
  }
  body[0] = instruction;
  std::copy(params.begin(), params.end(), body.begin() + 1);
  const std::size_t room = kMaxPacketBytes - kHeaderBytes - 2;
  const std::size_t stuffed =
      stuff({body.data(), params.size() + 1}, {out.bytes.data() + kHeaderBytes, room});
  if (stuffed == 0) {
    return false;
  }
  const std::size_t length = stuffed + 2;
  out.bytes[0] = 0xFF;
  out.bytes[1] = 0xFF;
  out.bytes[2] = 0xFD;
  out.bytes[3] = 0x00;
  out.bytes[4] = id;
  out.bytes[5] = static_cast<std::uint8_t>(length & 0xFF);
  out.bytes[6] = static_cast<std::uint8_t>(length >> 8);
  const std::size_t crc_at = kHeaderBytes + stuffed;
  const std::uint16_t crc = crc16({out.bytes.data(), crc_at});
  out.bytes[crc_at] = static_cast<std::uint8_t>(crc & 0xFF);  // CRC low byte first
  out.bytes[crc_at + 1] = static_cast<std::uint8_t>(crc >> 8);
  out.size = crc_at + 2;
  return true;
}

bool encode_status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> params,
                   PacketBuffer& out) noexcept {
  std::array<std::uint8_t, kMaxPacketBytes> p{};
  if (params.size() + 1 > p.size()) {
    out.size = 0;
    return false;
  }
  p[0] = error;
  std::copy(params.begin(), params.end(), p.begin() + 1);
  return encode(id, static_cast<std::uint8_t>(Instruction::status), {p.data(), params.size() + 1}, out);
}

void Decoder::push(std::uint8_t byte) noexcept {
  ++stats_.bytes_in;
  if (size_ == kMaxPacketBytes) {
    drop_front(1);
  }
  buf_[size_++] = byte;
}

void Decoder::drop_front(std::size_t n) noexcept {
  n = std::min(n, size_);
  std::memmove(buf_, buf_ + n, size_ - n);
  size_ -= n;
}

bool Decoder::pop(StatusPacket& out) noexcept {
  static constexpr std::uint8_t kHeader[4] = {0xFF, 0xFF, 0xFD, 0x00};
  for (;;) {
    std::size_t skip = 0;
    while (skip < size_ && buf_[skip] != 0xFF) {
      ++skip;
    }
    if (skip > 0) {
      stats_.bytes_discarded += skip;
      drop_front(skip);
    }
    // Match as much of the header as is buffered; a mismatch costs one byte.
    const std::size_t have = std::min<std::size_t>(size_, 4);
    if (std::memcmp(buf_, kHeader, have) != 0) {
      ++stats_.bytes_discarded;
      drop_front(1);
      continue;
    }
    if (size_ < kHeaderBytes) {
      return false;
    }
    const std::uint8_t id = buf_[4];
    const std::size_t length = static_cast<std::size_t>(buf_[5] | (buf_[6] << 8));
    const std::size_t total = kHeaderBytes + length;
    // A status packet has at least INST, ERROR and the CRC (LEN >= 4).
    if (id == 0xFD || id == 0xFF || length < 4 || total > kMaxPacketBytes) {
      ++stats_.malformed;
      ++stats_.bytes_discarded;
      drop_front(1);
      continue;
    }
    if (size_ < total) {
      return false;
    }
    const std::uint16_t crc_rx = static_cast<std::uint16_t>(buf_[total - 2] | (buf_[total - 1] << 8));
    if (crc16({buf_, total - 2}) != crc_rx) {
      ++stats_.checksum_errors;
      ++stats_.bytes_discarded;
      drop_front(1);
      continue;
    }
    if (buf_[7] != static_cast<std::uint8_t>(Instruction::status)) {
      ++stats_.malformed;  // a well-formed instruction packet: echo or another master
      drop_front(total);
      continue;
    }
    std::uint8_t body[kMaxPacketBytes];
    const std::size_t n = unstuff({buf_ + 8, total - 10}, {body, sizeof body});
    if (n < 1 || n - 1 > out.params.size()) {
      ++stats_.malformed;
      drop_front(total);
      continue;
    }
    out.id = id;
    out.error = body[0];
    out.n_params = n - 1;
    std::memcpy(out.params.data(), body + 1, out.n_params);
    ++stats_.packets_ok;
    drop_front(total);
    return true;
  }
}

}  // namespace pointing::drivers::dynamixel::v2
