#include "drivers/i2c/socket_protocol.hpp"

namespace pointing::drivers::i2c::wire {
namespace {

void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v & 0xFF));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}
std::uint16_t get_u16(std::span<const std::uint8_t> b, std::size_t i) {
  return static_cast<std::uint16_t>(b[i] | (b[i + 1] << 8));
}

}  // namespace

void encode_request(std::uint8_t addr7, std::uint16_t seq, std::span<const std::uint8_t> tx,
                    std::uint16_t rx_len, std::vector<std::uint8_t>& out) {
  out.push_back(kRequestMagic0);
  out.push_back(kRequestMagic1);
  out.push_back(kVersion);
  out.push_back(kOpTransfer);
  out.push_back(addr7);
  put_u16(out, seq);
  put_u16(out, static_cast<std::uint16_t>(tx.size()));
  put_u16(out, rx_len);
  out.insert(out.end(), tx.begin(), tx.end());
}

void encode_response(const Response& r, std::vector<std::uint8_t>& out) {
  out.push_back(kResponseMagic0);
  out.push_back(kResponseMagic1);
  out.push_back(kVersion);
  out.push_back(static_cast<std::uint8_t>(r.status));
  put_u16(out, r.seq);
  const auto e = static_cast<std::uint32_t>(r.sys_errno);
  put_u16(out, static_cast<std::uint16_t>(e & 0xFFFF));
  put_u16(out, static_cast<std::uint16_t>(e >> 16));
  put_u16(out, static_cast<std::uint16_t>(r.rx.size()));
  out.insert(out.end(), r.rx.begin(), r.rx.end());
}

Parse parse_request(std::span<const std::uint8_t> buf, Request& out, std::size_t& consumed) {
  // Reject a wrong prefix as soon as its bytes arrive, so garbage is detected early.
  const std::uint8_t prefix[4] = {kRequestMagic0, kRequestMagic1, kVersion, kOpTransfer};
  for (std::size_t i = 0; i < 4 && i < buf.size(); ++i) {
    if (buf[i] != prefix[i]) return Parse::bad;
  }
  if (buf.size() < kRequestHeaderBytes) return Parse::need_more;
  if (buf[4] > 0x7F) return Parse::bad;
  const std::uint16_t tx_len = get_u16(buf, 7);
  const std::uint16_t rx_len = get_u16(buf, 9);
  if (tx_len > kMaxPayloadBytes || rx_len > kMaxPayloadBytes) return Parse::bad;
  if (buf.size() < kRequestHeaderBytes + tx_len) return Parse::need_more;
  out.addr7 = buf[4];
  out.seq = get_u16(buf, 5);
  out.rx_len = rx_len;
  out.tx.assign(buf.begin() + kRequestHeaderBytes, buf.begin() + kRequestHeaderBytes + tx_len);
  consumed = kRequestHeaderBytes + tx_len;
  return Parse::ok;
}

Parse parse_response(std::span<const std::uint8_t> buf, Response& out, std::size_t& consumed) {
  const std::uint8_t prefix[3] = {kResponseMagic0, kResponseMagic1, kVersion};
  for (std::size_t i = 0; i < 3 && i < buf.size(); ++i) {
    if (buf[i] != prefix[i]) return Parse::bad;
  }
  if (buf.size() < kResponseHeaderBytes) return Parse::need_more;
  if (buf[3] > static_cast<std::uint8_t>(I2cError::disconnected)) return Parse::bad;
  const std::uint16_t rx_len = get_u16(buf, 10);
  if (rx_len > kMaxPayloadBytes) return Parse::bad;
  if (buf.size() < kResponseHeaderBytes + rx_len) return Parse::need_more;
  out.status = static_cast<I2cError>(buf[3]);
  out.seq = get_u16(buf, 4);
  out.sys_errno = static_cast<std::int32_t>(static_cast<std::uint32_t>(get_u16(buf, 6)) |
                                            (static_cast<std::uint32_t>(get_u16(buf, 8)) << 16));
  out.rx.assign(buf.begin() + kResponseHeaderBytes, buf.begin() + kResponseHeaderBytes + rx_len);
  consumed = kResponseHeaderBytes + rx_len;
  return Parse::ok;
}

}  // namespace pointing::drivers::i2c::wire
