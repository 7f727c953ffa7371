#include "daemon/telemetry/reader.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <fmt/format.h>

#include "daemon/telemetry/crc32.hpp"

namespace pointing::telemetry {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

bool read_whole_file(const std::string& path, std::vector<std::byte>& out, std::string& error) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    // A directory "opens" as an ifstream and reports a nonsense size.
    error = std::filesystem::is_directory(path, ec) ? "is a directory, not a telemetry file"
                                                    : "not a regular file";
    return false;
  }
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) {
    error = std::strerror(errno);
    return false;
  }
  const std::streamsize size = in.tellg();
  if (size < 0) {
    error = "cannot determine size";
    return false;
  }
  out.resize(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(out.data()), size)) {
    error = "read failed";
    return false;
  }
  return true;
}

std::string_view header_error_text(HeaderError e) {
  switch (e) {
    case HeaderError::too_short:
      return "file shorter than its header (torn while being created)";
    case HeaderError::bad_magic:
      return "no telemetry file magic";
    case HeaderError::bad_crc:
      return "header CRC mismatch";
    case HeaderError::malformed:
      return "header malformed";
  }
  return "header unreadable";
}

}  // namespace

std::string to_string(const ReadWarning& w) {
  return fmt::format("{}: offset {}: {}", w.file, w.offset, w.message);
}

ReadSummary read_log_bytes(std::span<const std::byte> bytes, const std::string& name,
                           const RecordFn& on_record, const WarningFn& on_warning) {
  ReadSummary summary;
  summary.files = 1;
  auto warn = [&](std::uint64_t offset, std::string msg) {
    if (on_warning) on_warning(ReadWarning{name, offset, std::move(msg)});
  };

  HeaderError herr{};
  std::size_t size_hint = 0;
  FileHeader header;
  std::size_t pos = 0;
  if (auto d = decode_header(bytes, herr, &size_hint)) {
    header = std::move(d->header);
    pos = d->size;
  } else {
    // Fall back to this build's tables so intact frames after a damaged header still read.
    header.kinds = builtin_schema();
    if (herr == HeaderError::too_short && bytes.size() < 64) {
      warn(0, std::string(header_error_text(herr)));
      summary.bytes_skipped = bytes.size();
      return summary;
    }
    warn(0, fmt::format("{}; using built-in schema v{}", header_error_text(herr), kSchemaVersion));
    pos = (herr == HeaderError::bad_crc && size_hint <= bytes.size()) ? size_hint : 0;
  }

  std::size_t bad_start = kNone;
  auto close_bad_region = [&](std::size_t end, bool at_eof) {
    if (bad_start == kNone) return;
    ++summary.corrupt_regions;
    summary.bytes_skipped += end - bad_start;
    warn(bad_start, at_eof ? fmt::format("torn or corrupt tail, {} bytes skipped", end - bad_start)
                           : fmt::format("corrupt region of {} bytes skipped, resynchronised at offset {}",
                                         end - bad_start, end));
    bad_start = kNone;
  };

  const std::size_t n = bytes.size();
  std::uint64_t unknown_kinds = 0;
  while (pos < n) {
    if (pos + kFrameOverhead <= n && bytes[pos] == kFrameMarker0 && bytes[pos + 1] == kFrameMarker1) {
      std::uint16_t len = 0;
      std::memcpy(&len, bytes.data() + pos + 2, sizeof len);
      if (len <= kMaxPayload && pos + kFrameOverhead + len <= n) {
        std::uint32_t stored = 0;
        std::memcpy(&stored, bytes.data() + pos + kFrameHeaderSize + len, sizeof stored);
        if (crc32(bytes.subspan(pos + 2, kFrameHeaderSize - 2 + len)) == stored) {
          close_bad_region(pos, false);
          const auto kind = static_cast<std::uint8_t>(bytes[pos + 4]);
          std::uint32_t seq = 0;
          std::memcpy(&seq, bytes.data() + pos + 6, sizeof seq);
          const auto payload = bytes.subspan(pos + kFrameHeaderSize, len);
          if (kind == kSyncKind) {
            ++summary.sync_frames;
            summary.last_sync_seq = seq;
            summary.any_sync = true;
          } else {
            const KindSchema* schema = find_kind(header.kinds, kind);
            if (schema == nullptr && unknown_kinds++ == 0)
              warn(pos, fmt::format("record kind {} not in the file's tables; such records skipped", kind));
            ++summary.records;
            if (on_record) on_record(RecordView{&header, schema, kind, seq, payload, &name, pos});
          }
          pos += kFrameOverhead + len;
          continue;
        }
      }
    }
    if (bad_start == kNone) bad_start = pos;
    ++pos;
  }
  close_bad_region(n, true);
  return summary;
}

ReadSummary read_log_files(const std::vector<std::string>& paths, const RecordFn& on_record,
                           const WarningFn& on_warning) {
  ReadSummary total;
  std::vector<std::byte> bytes;
  for (const auto& path : paths) {
    std::string error;
    if (!read_whole_file(path, bytes, error)) {
      if (on_warning) on_warning(ReadWarning{path, 0, "cannot read: " + error});
      continue;
    }
    const ReadSummary s = read_log_bytes(bytes, path, on_record, on_warning);
    total.files += s.files;
    total.records += s.records;
    total.sync_frames += s.sync_frames;
    total.corrupt_regions += s.corrupt_regions;
    total.bytes_skipped += s.bytes_skipped;
    if (s.any_sync) {
      total.last_sync_seq = s.last_sync_seq;
      total.any_sync = true;
    }
  }
  return total;
}

std::optional<FileHeader> read_log_header(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = std::strerror(errno);
    return std::nullopt;
  }
  // Headers are a few KiB; read up to 1 MiB and let decode_header find the end.
  std::vector<std::byte> bytes(1 << 20);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  HeaderError herr{};
  auto d = decode_header(bytes, herr);
  if (!d) {
    error = std::string(header_error_text(herr));
    return std::nullopt;
  }
  return std::move(d->header);
}

}  // namespace pointing::telemetry
