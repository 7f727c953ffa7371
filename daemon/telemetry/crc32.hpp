#pragma once
// CRC-32 (IEEE 802.3 / zlib polynomial 0x04C11DB7, reflected as 0xEDB88320, init and final XOR
// 0xFFFFFFFF): the check value of "123456789" is 0xCBF43926. Detects every burst error up to 32 bits,
// which is what a torn or bit-rotted SD sector looks like.
#include <cstddef>
#include <cstdint>
#include <span>

namespace pointing::telemetry {

// crc32(b) == crc32_update(crc32_update(0, b[0..k]), b[k..]) for incremental use.
std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::byte> bytes) noexcept;
inline std::uint32_t crc32(std::span<const std::byte> bytes) noexcept { return crc32_update(0, bytes); }

}  // namespace pointing::telemetry
