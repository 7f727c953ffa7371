#include "drivers/servo/dynamixel/protocol1.hpp"

#include <algorithm>
#include <cstring>

namespace pointing::drivers::dynamixel::v1 {

std::uint8_t checksum(std::span<const std::uint8_t> id_through_last_param) noexcept {
  unsigned sum = 0;
  for (std::uint8_t b : id_through_last_param) {
    sum += b;
  }
  return static_cast<std::uint8_t>(~sum & 0xFFU);
}

bool encode(std::uint8_t id, std::uint8_t instruction_or_error, std::span<const std::uint8_t> params,
            PacketBuffer& out) noexcept {
  const std::size_t total = params.size() + kOverheadBytes;
  if (total > kMaxPacketBytes) {
    out.size = 0;
    return false;
  }
  out.bytes[0] = 0xFF;
  out.bytes[1] = 0xFF;
  out.bytes[2] = id;
  out.bytes[3] = static_cast<std::uint8_t>(params.size() + 2);
  out.bytes[4] = instruction_or_error;
  std::copy(params.begin(), params.end(), out.bytes.begin() + 5);
  out.bytes[total - 1] = checksum({out.bytes.data() + 2, total - 3});
  out.size = total;
  return true;
}

void Decoder::push(std::uint8_t byte) noexcept {
  ++stats_.bytes_in;
  if (size_ == kMaxPacketBytes) {  // caller did not pop; no frame can be this long anyway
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
  for (;;) {
    // Hunt for FF FF followed by a byte that is not FF (FF FF FF: the first FF is noise).
    std::size_t skip = 0;
    while (skip < size_ && buf_[skip] != 0xFF) {
      ++skip;
    }
    if (skip > 0) {
      stats_.bytes_discarded += skip;
      drop_front(skip);
    }
    if (size_ < 3) {
      return false;
    }
    if (buf_[1] != 0xFF || buf_[2] == 0xFF) {
      ++stats_.bytes_discarded;
      drop_front(1);
      continue;
    }
    const std::uint8_t id = buf_[2];
    if (id > kMaxIdV1 && id != kBroadcastId) {
      ++stats_.malformed;
      ++stats_.bytes_discarded;
      drop_front(1);
      continue;
    }
    if (size_ < 4) {
      return false;
    }
    const std::size_t length = buf_[3];
    const std::size_t total = length + 4;
    if (length < 2 || total > kMaxPacketBytes) {
      ++stats_.malformed;
      ++stats_.bytes_discarded;
      drop_front(1);
      continue;
    }
    if (size_ < total) {
      return false;
    }
    if (checksum({buf_ + 2, total - 3}) != buf_[total - 1]) {
      ++stats_.checksum_errors;
      ++stats_.bytes_discarded;
      drop_front(1);
      continue;
    }
    if ((buf_[4] & 0x80) != 0) {  // ERROR bit 7 is always 0; DynamixelSDK rejects such a packet
      ++stats_.malformed;
      ++stats_.bytes_discarded;
      drop_front(1);
      continue;
    }
    out.id = id;
    out.error = buf_[4];
    out.n_params = length - 2;
    std::memcpy(out.params.data(), buf_ + 5, out.n_params);
    ++stats_.packets_ok;
    drop_front(total);
    return true;
  }
}

}  // namespace pointing::drivers::dynamixel::v1
