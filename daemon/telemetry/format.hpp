#pragma once
// The on-disk format (specified in README.md "On-disk format"; this file is its C++ form).
//
//   file   := header frame*
//   header := magic[8] u16 format_version u16 schema_version u32 header_size u32 run u32 part
//             i64 start_mono_ns i64 start_utc_ns u8 start_utc_source char boot_id[36]
//             u8 kind_count kind_table* u32 crc32(header bytes before it)
//   frame  := u8 0xA5 u8 0x5A u16 payload_len u8 kind u8 reserved(0) u32 seq payload u32 crc32
//             (the CRC covers payload_len .. payload, i.e. everything after the two marker bytes)
//
// All integers little-endian. A record's payload is its struct's bytes; the header's field tables
// say where each field lives. Kind 0xFF is a sync frame (payload: 8-byte sync magic, i64
// t_mono_ns), written just before every fdatasync: a reader knows everything before the last sync
// frame reached the card. Like ULog's sync message and ArduPilot's 0xA3 0x95 header bytes, the
// frame marker lets a reader resynchronise after corruption; unlike them, a CRC per frame means a
// false marker inside a corrupted region is rejected.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "daemon/telemetry/schema.hpp"

namespace pointing::telemetry {

static_assert(std::endian::native == std::endian::little, "the log format is little-endian");

inline constexpr std::array<std::byte, 8> kFileMagic{std::byte{'P'},  std::byte{'T'},  std::byte{'L'},
                                                     std::byte{'M'},  std::byte{0x0D}, std::byte{0x0A},
                                                     std::byte{0x1A}, std::byte{0x0A}};
inline constexpr std::uint16_t kFormatVersion = 1;
inline constexpr std::byte kFrameMarker0{0xA5};
inline constexpr std::byte kFrameMarker1{0x5A};
inline constexpr std::size_t kFrameOverhead = 14;  // marker 2 + len 2 + kind 1 + reserved 1 + seq 4 + crc 4
inline constexpr std::size_t kFrameHeaderSize = 10;
inline constexpr std::uint16_t kMaxPayload = 4096;  // readers reject larger lengths as corruption
inline constexpr std::uint8_t kSyncKind = 0xFF;
inline constexpr std::array<std::byte, 8> kSyncMagic{std::byte{0xC3}, std::byte{0x1E}, std::byte{0x5B},
                                                     std::byte{0x97}, std::byte{0x00}, std::byte{0xFF},
                                                     std::byte{0x6D}, std::byte{0x2A}};
inline constexpr std::size_t kSyncPayloadSize = 16;
inline constexpr std::size_t kBootIdSize = 36;  // /proc/sys/kernel/random/boot_id, a UUID string

struct FileHeader {
  std::uint16_t format_version = kFormatVersion;
  std::uint16_t schema_version = kSchemaVersion;
  std::uint32_t run = 0;   // increments per daemon start (names sort by it; no RTC needed)
  std::uint32_t part = 0;  // increments per rotation within a run
  std::int64_t start_mono_ns = 0;
  std::int64_t start_utc_ns = 0;
  std::uint8_t start_utc_source = 0;
  std::string boot_id;  // up to 36 chars
  std::vector<KindSchema> kinds;
};

// Appends the encoded header to out.
void encode_header(const FileHeader& h, std::vector<std::byte>& out);

enum class HeaderError { too_short, bad_magic, bad_crc, malformed };
struct DecodedHeader {
  FileHeader header;
  std::size_t size = 0;  // bytes the header occupies
};
// Parses a header at the start of bytes. On bad_crc/malformed, `size_hint` (if non-null) gets the
// header_size field so the caller may skip it.
std::optional<DecodedHeader> decode_header(std::span<const std::byte> bytes, HeaderError& error,
                                           std::size_t* size_hint = nullptr);

// Appends one frame. payload.size() must be <= kMaxPayload.
void encode_frame(std::uint8_t kind, std::uint32_t seq, std::span<const std::byte> payload,
                  std::vector<std::byte>& out);

}  // namespace pointing::telemetry
