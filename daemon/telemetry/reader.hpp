#pragma once
// Reads telemetry log files: validates the header, walks frames, checks each CRC, and on a torn or
// corrupted region warns (file + byte offset) and resynchronises on the next frame marker whose CRC
// holds. Never throws on bad data; tolerates any byte sequence.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "daemon/telemetry/format.hpp"
#include "daemon/telemetry/schema.hpp"

namespace pointing::telemetry {

struct RecordView {
  const FileHeader* header = nullptr;  // the file's header (schema from the file itself)
  const KindSchema* schema = nullptr;  // this record's kind in the file's tables; null if unknown
  std::uint8_t kind = 0;
  std::uint32_t seq = 0;
  std::span<const std::byte> payload;
  const std::string* file = nullptr;
  std::uint64_t offset = 0;  // byte offset of the frame marker in the file
};

struct ReadWarning {
  std::string file;
  std::uint64_t offset = 0;
  std::string message;
};
std::string to_string(const ReadWarning& w);  // "FILE: offset N: message"

struct ReadSummary {
  std::uint64_t files = 0;
  std::uint64_t records = 0;
  std::uint64_t sync_frames = 0;
  std::uint64_t corrupt_regions = 0;
  std::uint64_t bytes_skipped = 0;
  std::uint32_t last_sync_seq = 0;  // seq carried by the last sync frame read
  bool any_sync = false;
};

using RecordFn = std::function<void(const RecordView&)>;
using WarningFn = std::function<void(const ReadWarning&)>;

// One file's bytes (already in memory). `name` is used in warnings.
ReadSummary read_log_bytes(std::span<const std::byte> bytes, const std::string& name,
                           const RecordFn& on_record, const WarningFn& on_warning);
// Files in the order given; an unreadable file is a warning, not an error.
ReadSummary read_log_files(const std::vector<std::string>& paths, const RecordFn& on_record,
                           const WarningFn& on_warning);
// Just the header (for tools that need the field tables before reading records).
std::optional<FileHeader> read_log_header(const std::string& path, std::string& error);

}  // namespace pointing::telemetry
