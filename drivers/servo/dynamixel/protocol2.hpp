#pragma once
// Dynamixel Protocol 2.0 framing (HARDWARE.md §5.3; e-Manual "Protocol 2.0"):
//   FF FF FD 00 ID LEN_L LEN_H INST PARAM... CRC_L CRC_H,   LEN = stuffed(INST+PARAMS) + 2,
//   CRC-16 poly 0x8005, init 0, MSB-first, no final XOR, over every byte before the CRC (after
//   stuffing); stuffing inserts FD after every FF FF FD inside INST..last param.
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/servo/dynamixel/packet.hpp"

namespace pointing::drivers::dynamixel::v2 {

inline constexpr std::size_t kHeaderBytes = 7;  // FF FF FD 00 ID LEN_L LEN_H

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0) noexcept;

// Stuff `in` (INST..params) into `out`; returns bytes written, 0 if `out` is too small.
std::size_t stuff(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) noexcept;
// Reverse of stuff(); returns bytes written (never more than in.size()).
std::size_t unstuff(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) noexcept;

// Any packet: instruction, or a status packet with instruction = 0x55 and params = ERROR + data.
bool encode(std::uint8_t id, std::uint8_t instruction, std::span<const std::uint8_t> params,
            PacketBuffer& out) noexcept;
bool encode_status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> params,
                   PacketBuffer& out) noexcept;

// Byte-stream status decoder, same contract as v1::Decoder. Valid frames whose INST is not 0x55
// (an echoed or foreign instruction packet) are consumed and counted as `malformed`.
class Decoder {
 public:
  void push(std::uint8_t byte) noexcept;
  bool pop(StatusPacket& out) noexcept;
  void reset() noexcept { size_ = 0; }
  std::size_t buffered() const noexcept { return size_; }
  const DecoderStats& stats() const noexcept { return stats_; }

 private:
  void drop_front(std::size_t n) noexcept;
  std::uint8_t buf_[kMaxPacketBytes]{};
  std::size_t size_ = 0;
  DecoderStats stats_{};
};

}  // namespace pointing::drivers::dynamixel::v2
