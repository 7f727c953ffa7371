#pragma once
// The framed protocol between SocketI2c (client, in the daemon) and I2cSocketServer (the bench's
// fake chips). One request frame → one response frame over a Unix stream socket; integers are
// little-endian. Layout and rules: drivers/i2c/README.md, "Socket protocol".
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "drivers/i2c/i2c_bus.hpp"

namespace pointing::drivers::i2c::wire {

inline constexpr std::uint8_t kRequestMagic0 = 'I';
inline constexpr std::uint8_t kRequestMagic1 = '2';
inline constexpr std::uint8_t kResponseMagic0 = 'i';
inline constexpr std::uint8_t kResponseMagic1 = '2';
inline constexpr std::uint8_t kVersion = 1;
inline constexpr std::uint8_t kOpTransfer = 1;
inline constexpr std::size_t kRequestHeaderBytes = 11;
inline constexpr std::size_t kResponseHeaderBytes = 12;
inline constexpr std::size_t kMaxPayloadBytes = kMaxTransferBytes;

struct Request {
  std::uint8_t addr7 = 0;
  std::uint16_t seq = 0;
  std::uint16_t rx_len = 0;
  std::vector<std::uint8_t> tx;
};

struct Response {
  std::uint16_t seq = 0;
  I2cError status = I2cError::none;
  std::int32_t sys_errno = 0;
  std::vector<std::uint8_t> rx;  // rx_len bytes on success, empty on failure
};

enum class Parse : std::uint8_t { need_more, ok, bad };

// Appends the encoded frame to out (no allocation beyond out's growth).
void encode_request(std::uint8_t addr7, std::uint16_t seq, std::span<const std::uint8_t> tx,
                    std::uint16_t rx_len, std::vector<std::uint8_t>& out);
void encode_response(const Response& r, std::vector<std::uint8_t>& out);

// Parse one frame from the front of buf. On ok, consumed = frame length. bad means the stream
// cannot be resynchronised (wrong magic/version/op, length above kMaxPayloadBytes): close it.
Parse parse_request(std::span<const std::uint8_t> buf, Request& out, std::size_t& consumed);
Parse parse_response(std::span<const std::uint8_t> buf, Response& out, std::size_t& consumed);

}  // namespace pointing::drivers::i2c::wire
