#include "daemon/telemetry/format.hpp"

#include <algorithm>
#include <cstring>

#include "daemon/telemetry/crc32.hpp"

namespace pointing::telemetry {
namespace {

template <typename T>
void put(std::vector<std::byte>& out, T v) {
  const auto* p = reinterpret_cast<const std::byte*>(&v);
  out.insert(out.end(), p, p + sizeof v);
}

void put_string(std::vector<std::byte>& out, const std::string& s) {
  const std::size_t n = std::min<std::size_t>(s.size(), 255);
  put<std::uint8_t>(out, static_cast<std::uint8_t>(n));
  const auto* p = reinterpret_cast<const std::byte*>(s.data());
  out.insert(out.end(), p, p + n);
}

// Bounds-checked little cursor over the header bytes.
class Cursor {
 public:
  explicit Cursor(std::span<const std::byte> b) : b_(b) {}
  template <typename T>
  bool get(T& v) {
    if (pos_ + sizeof v > b_.size()) return false;
    std::memcpy(&v, b_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return true;
  }
  bool get_bytes(std::size_t n, std::string& s) {
    if (pos_ + n > b_.size()) return false;
    s.assign(reinterpret_cast<const char*>(b_.data() + pos_), n);
    pos_ += n;
    return true;
  }
  bool get_string(std::string& s) {
    std::uint8_t n = 0;
    return get(n) && get_bytes(n, s);
  }
  std::size_t pos() const { return pos_; }

 private:
  std::span<const std::byte> b_;
  std::size_t pos_ = 0;
};

constexpr std::size_t kFixedHeaderSize = 8 + 2 + 2 + 4 + 4 + 4 + 8 + 8 + 1 + kBootIdSize + 1;

}  // namespace

void encode_header(const FileHeader& h, std::vector<std::byte>& out) {
  const std::size_t start = out.size();
  out.insert(out.end(), kFileMagic.begin(), kFileMagic.end());
  put<std::uint16_t>(out, h.format_version);
  put<std::uint16_t>(out, h.schema_version);
  const std::size_t size_pos = out.size();
  put<std::uint32_t>(out, 0);  // header_size, patched below
  put<std::uint32_t>(out, h.run);
  put<std::uint32_t>(out, h.part);
  put<std::int64_t>(out, h.start_mono_ns);
  put<std::int64_t>(out, h.start_utc_ns);
  put<std::uint8_t>(out, h.start_utc_source);
  std::array<char, kBootIdSize> boot{};
  std::copy_n(h.boot_id.begin(), std::min(h.boot_id.size(), kBootIdSize), boot.begin());
  for (char c : boot) put<char>(out, c);
  put<std::uint8_t>(out, static_cast<std::uint8_t>(h.kinds.size()));
  for (const auto& k : h.kinds) {
    put<std::uint8_t>(out, k.kind);
    put<std::uint16_t>(out, k.record_size);
    put_string(out, k.name);
    put<std::uint16_t>(out, static_cast<std::uint16_t>(k.fields.size()));
    for (const auto& f : k.fields) {
      put_string(out, f.name);
      put<std::uint8_t>(out, static_cast<std::uint8_t>(f.type));
      put<std::uint16_t>(out, f.count);
      put<std::uint16_t>(out, f.offset);
      put_string(out, f.unit);
    }
  }
  const auto header_size = static_cast<std::uint32_t>(out.size() - start + 4);
  std::memcpy(out.data() + size_pos, &header_size, sizeof header_size);
  const std::uint32_t crc = crc32(std::span<const std::byte>(out.data() + start, out.size() - start));
  put<std::uint32_t>(out, crc);
}

std::optional<DecodedHeader> decode_header(std::span<const std::byte> bytes, HeaderError& error,
                                           std::size_t* size_hint) {
  if (bytes.size() < kFixedHeaderSize + 4) {
    error = HeaderError::too_short;
    return std::nullopt;
  }
  if (!std::equal(kFileMagic.begin(), kFileMagic.end(), bytes.begin())) {
    error = HeaderError::bad_magic;
    return std::nullopt;
  }
  Cursor c(bytes.subspan(kFileMagic.size()));
  DecodedHeader d;
  FileHeader& h = d.header;
  std::uint32_t header_size = 0;
  c.get(h.format_version);
  c.get(h.schema_version);
  c.get(header_size);
  if (size_hint != nullptr) *size_hint = header_size;
  if (header_size < kFixedHeaderSize + 4 || header_size > bytes.size()) {
    error = header_size > bytes.size() && header_size < (1U << 20) ? HeaderError::too_short
                                                                   : HeaderError::malformed;
    return std::nullopt;
  }
  std::uint32_t stored_crc = 0;
  std::memcpy(&stored_crc, bytes.data() + header_size - 4, 4);
  if (crc32(bytes.first(header_size - 4)) != stored_crc) {
    error = HeaderError::bad_crc;
    return std::nullopt;
  }
  Cursor t(bytes.subspan(kFileMagic.size() + 8, header_size - 4 - kFileMagic.size() - 8));
  std::uint8_t kind_count = 0;
  bool ok = t.get(h.run) && t.get(h.part) && t.get(h.start_mono_ns) && t.get(h.start_utc_ns) &&
            t.get(h.start_utc_source) && t.get_bytes(kBootIdSize, h.boot_id) && t.get(kind_count);
  h.boot_id.resize(strnlen(h.boot_id.c_str(), h.boot_id.size()));
  for (std::uint8_t i = 0; ok && i < kind_count; ++i) {
    KindSchema k;
    std::uint16_t field_count = 0;
    ok = t.get(k.kind) && t.get(k.record_size) && t.get_string(k.name) && t.get(field_count);
    for (std::uint16_t j = 0; ok && j < field_count; ++j) {
      FieldDesc f;
      std::uint8_t type = 0;
      ok = t.get_string(f.name) && t.get(type) && t.get(f.count) && t.get(f.offset) && t.get_string(f.unit);
      f.type = static_cast<FieldType>(type);
      k.fields.push_back(std::move(f));
    }
    h.kinds.push_back(std::move(k));
  }
  if (!ok) {
    error = HeaderError::malformed;
    return std::nullopt;
  }
  d.size = header_size;
  return d;
}

void encode_frame(std::uint8_t kind, std::uint32_t seq, std::span<const std::byte> payload,
                  std::vector<std::byte>& out) {
  const std::size_t start = out.size();
  out.push_back(kFrameMarker0);
  out.push_back(kFrameMarker1);
  put<std::uint16_t>(out, static_cast<std::uint16_t>(payload.size()));
  put<std::uint8_t>(out, kind);
  put<std::uint8_t>(out, 0);
  put<std::uint32_t>(out, seq);
  out.insert(out.end(), payload.begin(), payload.end());
  const std::uint32_t crc = crc32(std::span<const std::byte>(out.data() + start + 2, out.size() - start - 2));
  put<std::uint32_t>(out, crc);
}

}  // namespace pointing::telemetry
