#pragma once
// The self-describing field tables: for every record kind, the name, type, element count, unit and
// byte offset of each field. Written into every log file's header (format.hpp), so a reader can
// export any field by name without knowing the C++ structs, and files written by a newer daemon
// (with more fields) still read.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/telemetry/records.hpp"

namespace pointing::telemetry {

// On-disk type codes (never renumber).
enum class FieldType : std::uint8_t {
  i8 = 1,
  u8 = 2,
  i16 = 3,
  u16 = 4,
  i32 = 5,
  u32 = 6,
  i64 = 7,
  u64 = 8,
  f32 = 9,
  f64 = 10,
  boolean = 11,
  text = 12,  // char array, NUL-padded
};

std::size_t field_type_size(FieldType t) noexcept;  // 0 for unknown codes
std::string_view field_type_name(FieldType t) noexcept;

struct FieldDesc {
  std::string name;
  FieldType type = FieldType::u8;
  std::uint16_t count = 1;   // array length (1 for scalars; text length for FieldType::text)
  std::uint16_t offset = 0;  // byte offset in the payload
  std::string unit;
};

struct KindSchema {
  std::uint8_t kind = 0;
  std::string name;
  std::uint16_t record_size = 0;  // payload bytes
  std::vector<FieldDesc> fields;

  const FieldDesc* find(std::string_view field_name) const noexcept;
};

// The tables of the structs compiled into this build, in RecordKind order.
const std::vector<KindSchema>& builtin_schema();
const KindSchema* find_kind(std::span<const KindSchema> schema, std::uint8_t kind) noexcept;
std::string_view kind_name(RecordKind k) noexcept;

// Decodes element `index` of a numeric field from a payload as double (text fields give 0).
// The payload is bounds-checked against the field: out of range gives false.
bool read_field_as_double(std::span<const std::byte> payload, const FieldDesc& f, std::size_t index,
                          double& out) noexcept;
// Integer fields as int64/uint64 exactly (so ns timestamps survive export); false for non-integers.
bool read_field_as_int(std::span<const std::byte> payload, const FieldDesc& f, std::size_t index,
                       std::int64_t& out_signed, std::uint64_t& out_unsigned, bool& is_unsigned) noexcept;
// A text field's bytes up to the first NUL.
std::string read_field_as_text(std::span<const std::byte> payload, const FieldDesc& f);

}  // namespace pointing::telemetry
