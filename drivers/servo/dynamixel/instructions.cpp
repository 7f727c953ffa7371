#include "drivers/servo/dynamixel/instructions.hpp"

#include <algorithm>
#include <array>

#include "drivers/servo/dynamixel/protocol1.hpp"
#include "drivers/servo/dynamixel/protocol2.hpp"

namespace pointing::drivers::dynamixel {

namespace {

using Params = std::array<std::uint8_t, kMaxPacketBytes>;

bool emit(Protocol p, std::uint8_t id, Instruction inst, const Params& params, std::size_t n,
          PacketBuffer& out) noexcept {
  const auto code = static_cast<std::uint8_t>(inst);
  return p == Protocol::v1 ? v1::encode(id, code, {params.data(), n}, out)
                           : v2::encode(id, code, {params.data(), n}, out);
}

bool fail(PacketBuffer& out) noexcept {
  out.size = 0;
  return false;
}

// Appends an address or length field: 1 byte on 1.0 (must fit), 2 bytes LE on 2.0.
bool put_field(Protocol p, std::uint16_t v, Params& params, std::size_t& n) noexcept {
  if (p == Protocol::v1) {
    if (v > 0xFF || n + 1 > params.size()) {
      return false;
    }
    params[n++] = static_cast<std::uint8_t>(v);
    return true;
  }
  if (n + 2 > params.size()) {
    return false;
  }
  put_le(v, 2, &params[n]);
  n += 2;
  return true;
}

}  // namespace

bool build_ping(Protocol p, std::uint8_t id, PacketBuffer& out) noexcept {
  return emit(p, id, Instruction::ping, Params{}, 0, out);
}

bool build_read(Protocol p, std::uint8_t id, std::uint16_t address, std::uint16_t length,
                PacketBuffer& out) noexcept {
  Params params{};
  std::size_t n = 0;
  if (length == 0 || !put_field(p, address, params, n) || !put_field(p, length, params, n)) {
    return fail(out);
  }
  return emit(p, id, Instruction::read, params, n, out);
}

bool build_write(Protocol p, std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data,
                 PacketBuffer& out) noexcept {
  Params params{};
  std::size_t n = 0;
  if (data.empty() || !put_field(p, address, params, n) || n + data.size() > params.size()) {
    return fail(out);
  }
  std::copy(data.begin(), data.end(), params.begin() + static_cast<std::ptrdiff_t>(n));
  n += data.size();
  return emit(p, id, Instruction::write, params, n, out);
}

bool build_sync_write(Protocol p, std::uint16_t address, std::uint16_t length,
                      std::span<const SyncWriteEntry> entries, PacketBuffer& out) noexcept {
  Params params{};
  std::size_t n = 0;
  if (length == 0 || entries.empty() || !put_field(p, address, params, n) ||
      !put_field(p, length, params, n)) {
    return fail(out);
  }
  for (const auto& e : entries) {
    if (e.data.size() != length || n + 1 + length > params.size()) {
      return fail(out);
    }
    params[n++] = e.id;
    std::copy(e.data.begin(), e.data.end(), params.begin() + static_cast<std::ptrdiff_t>(n));
    n += length;
  }
  return emit(p, kBroadcastId, Instruction::sync_write, params, n, out);
}

bool build_bulk_read(Protocol p, std::span<const BulkReadEntry> entries, PacketBuffer& out) noexcept {
  Params params{};
  std::size_t n = 0;
  if (entries.empty()) {
    return fail(out);
  }
  if (p == Protocol::v1) {
    params[n++] = 0x00;  // 1.0 BULK_READ starts with a 0x00 parameter (e-Manual)
    for (const auto& e : entries) {
      if (e.length == 0 || e.length > 0xFF || e.address > 0xFF || n + 3 > params.size()) {
        return fail(out);
      }
      params[n++] = static_cast<std::uint8_t>(e.length);  // 1.0 order: length, ID, address
      params[n++] = e.id;
      params[n++] = static_cast<std::uint8_t>(e.address);
    }
  } else {
    for (const auto& e : entries) {
      if (e.length == 0 || n + 5 > params.size()) {
        return fail(out);
      }
      params[n++] = e.id;  // 2.0 order: ID, address (2), length (2)
      put_le(e.address, 2, &params[n]);
      put_le(e.length, 2, &params[n + 2]);
      n += 4;
    }
  }
  return emit(p, kBroadcastId, Instruction::bulk_read, params, n, out);
}

bool build_sync_read(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                     PacketBuffer& out) noexcept {
  Params params{};
  std::size_t n = 0;
  if (length == 0 || ids.empty() || 4 + ids.size() > params.size()) {
    return fail(out);
  }
  put_le(address, 2, &params[0]);
  put_le(length, 2, &params[2]);
  n = 4;
  for (std::uint8_t id : ids) {
    params[n++] = id;
  }
  return emit(Protocol::v2, kBroadcastId, Instruction::sync_read, params, n, out);
}

}  // namespace pointing::drivers::dynamixel
