#pragma once
// Dynamixel Protocol 1.0 framing (HARDWARE.md §5.1–5.2; e-Manual "Protocol 1.0"):
//   FF FF ID LENGTH INSTRUCTION|ERROR PARAM... CHECKSUM,  LENGTH = N + 2,
//   CHECKSUM = ~(ID + LENGTH + INSTRUCTION + PARAMS) & 0xFF.
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/servo/dynamixel/packet.hpp"

namespace pointing::drivers::dynamixel::v1 {

// DynamixelSDK's Protocol 1.0 buffer size; the LENGTH byte could express more, no servo accepts it.
inline constexpr std::size_t kMaxPacketBytes = 250;
inline constexpr std::size_t kOverheadBytes = 6;  // FF FF ID LEN INST CHK

std::uint8_t checksum(std::span<const std::uint8_t> id_through_last_param) noexcept;

// Instruction packet (or, with `instruction_or_error` = ERROR, a status packet: the fake and the
// tests use that). False if the packet would exceed kMaxPacketBytes.
bool encode(std::uint8_t id, std::uint8_t instruction_or_error, std::span<const std::uint8_t> params,
            PacketBuffer& out) noexcept;

// Byte-stream status decoder. push() every received byte, then pop() until it returns false.
// Resynchronises on garbage: a frame with a bad checksum or impossible header loses only its
// first byte, so a valid packet that follows (or hides inside) it is still found.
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

}  // namespace pointing::drivers::dynamixel::v1
