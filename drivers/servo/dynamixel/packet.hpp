#pragma once
// Dynamixel packet vocabulary shared by the Protocol 1.0 and 2.0 codecs (HARDWARE.md §5; ROBOTIS
// e-Manual "Protocol 1.0" and "Protocol 2.0"). Fixed-capacity buffers: no allocation per packet.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace pointing::drivers::dynamixel {

enum class Protocol : std::uint8_t { v1 = 1, v2 = 2 };

// Instruction codes, e-Manual instruction tables (HARDWARE.md §5.1, §5.3).
enum class Instruction : std::uint8_t {
  ping = 0x01,
  read = 0x02,
  write = 0x03,
  reg_write = 0x04,
  action = 0x05,
  factory_reset = 0x06,
  reboot = 0x08,     // 2.0 only
  status = 0x55,     // 2.0 status packet marker
  sync_read = 0x82,  // 2.0 only
  sync_write = 0x83,
  bulk_read = 0x92,
  bulk_write = 0x93,  // 2.0 only
};

inline constexpr std::uint8_t kBroadcastId = 0xFE;  // all execute, none reply (2.0 PING excepted)
inline constexpr std::uint8_t kMaxIdV1 = 253;       // 1.0 IDs 0..253
inline constexpr std::uint8_t kMaxIdV2 = 252;       // 2.0 IDs 0..252

// Largest packet either codec builds or accepts. DynamixelSDK uses 250 (1.0) and 1024 (2.0); a
// pointing driver never needs more than a 21-byte state block, so 512 keeps buffers small.
inline constexpr std::size_t kMaxPacketBytes = 512;
inline constexpr std::size_t kMaxStatusParams = 256;

struct PacketBuffer {
  std::array<std::uint8_t, kMaxPacketBytes> bytes{};
  std::size_t size = 0;
  std::span<const std::uint8_t> span() const noexcept { return {bytes.data(), size}; }
  bool empty() const noexcept { return size == 0; }
};

// A decoded status packet. For 1.0, `error` is the ERROR byte (bit flags); for 2.0 it is the
// ERROR field after INST 0x55 (bit 7 alert, bits 6:0 error number). Params are unstuffed.
struct StatusPacket {
  std::uint8_t id = 0;
  std::uint8_t error = 0;
  std::array<std::uint8_t, kMaxStatusParams> params{};
  std::size_t n_params = 0;
  std::span<const std::uint8_t> param_span() const noexcept { return {params.data(), n_params}; }
};

// Stream decoder statistics: every discarded byte and rejected frame is counted.
struct DecoderStats {
  std::uint64_t bytes_in = 0;
  std::uint64_t packets_ok = 0;
  std::uint64_t checksum_errors = 0;  // 1.0 checksum or 2.0 CRC mismatch
  std::uint64_t malformed = 0;        // bad length/ID/error byte, oversize, non-status 2.0 frame
  std::uint64_t bytes_discarded = 0;  // bytes dropped while resynchronising
};

// Little-endian helpers (both protocols put multi-byte fields low byte first).
constexpr std::uint16_t le16(std::span<const std::uint8_t> b, std::size_t i) noexcept {
  return static_cast<std::uint16_t>(b[i] | (b[i + 1] << 8));
}
constexpr std::uint32_t le32(std::span<const std::uint8_t> b, std::size_t i) noexcept {
  return static_cast<std::uint32_t>(b[i]) | (static_cast<std::uint32_t>(b[i + 1]) << 8) |
         (static_cast<std::uint32_t>(b[i + 2]) << 16) | (static_cast<std::uint32_t>(b[i + 3]) << 24);
}

}  // namespace pointing::drivers::dynamixel
