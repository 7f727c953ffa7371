#pragma once
// Protocol-generic instruction builders (HARDWARE.md §5.1, §5.3 parameter layouts). 1.0 uses
// 8-bit addresses/lengths, 2.0 16-bit little-endian. Each returns false (and an empty buffer) if
// the request cannot be expressed: 1.0 address/length > 255, 2.0-only instruction on 1.0, or the
// packet would not fit.
#include <cstdint>
#include <span>

#include "drivers/servo/dynamixel/packet.hpp"

namespace pointing::drivers::dynamixel {

struct SyncWriteEntry {
  std::uint8_t id;
  std::span<const std::uint8_t> data;  // exactly `length` bytes
};

struct BulkReadEntry {
  std::uint8_t id;
  std::uint16_t address;
  std::uint16_t length;
};

bool build_ping(Protocol p, std::uint8_t id, PacketBuffer& out) noexcept;
bool build_read(Protocol p, std::uint8_t id, std::uint16_t address, std::uint16_t length,
                PacketBuffer& out) noexcept;
bool build_write(Protocol p, std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data,
                 PacketBuffer& out) noexcept;
// Broadcast: each entry's data goes to its own ID; no servo replies.
bool build_sync_write(Protocol p, std::uint16_t address, std::uint16_t length,
                      std::span<const SyncWriteEntry> entries, PacketBuffer& out) noexcept;
// Broadcast: the servos reply one after the other, in entry order.
bool build_bulk_read(Protocol p, std::span<const BulkReadEntry> entries, PacketBuffer& out) noexcept;
// 2.0 only: the same block from several IDs.
bool build_sync_read(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                     PacketBuffer& out) noexcept;

// Encode an unsigned value of 1, 2 or 4 bytes little-endian (the control tables' encoding).
inline void put_le(std::uint32_t value, std::size_t n_bytes, std::uint8_t* out) noexcept {
  for (std::size_t i = 0; i < n_bytes; ++i) {
    out[i] = static_cast<std::uint8_t>((value >> (8 * i)) & 0xFFU);
  }
}

}  // namespace pointing::drivers::dynamixel
