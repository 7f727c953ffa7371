#include "daemon/telemetry/schema.hpp"

#include <cstring>

namespace pointing::telemetry {
namespace {

template <typename T>
constexpr FieldType field_type_of() {
  if constexpr (std::is_same_v<T, bool>)
    return FieldType::boolean;
  else if constexpr (std::is_same_v<T, char>)
    return FieldType::text;
  else if constexpr (std::is_same_v<T, std::int8_t>)
    return FieldType::i8;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return FieldType::u8;
  else if constexpr (std::is_same_v<T, std::int16_t>)
    return FieldType::i16;
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return FieldType::u16;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return FieldType::i32;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return FieldType::u32;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return FieldType::i64;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return FieldType::u64;
  else if constexpr (std::is_same_v<T, float>)
    return FieldType::f32;
  else if constexpr (std::is_same_v<T, double>)
    return FieldType::f64;
  else
    static_assert(sizeof(T) == 0, "no telemetry field type for this C++ type");
}

// The same X-macro lists as records.hpp, expanded into table rows.
#define POINTING_TLM_ROW_SCALAR(type, name, unit) \
  FieldDesc{#name, field_type_of<type>(), 1, static_cast<std::uint16_t>(offsetof(Rec, name)), unit},
#define POINTING_TLM_ROW_ARRAY(type, name, n, unit) \
  FieldDesc{#name, field_type_of<type>(), n, static_cast<std::uint16_t>(offsetof(Rec, name)), unit},

template <typename Rec>
KindSchema make_kind(std::string name, std::vector<FieldDesc> fields) {
  static_assert(sizeof(Rec) <= 0xFFFF);
  return KindSchema{static_cast<std::uint8_t>(KindOf<Rec>::value), std::move(name),
                    static_cast<std::uint16_t>(sizeof(Rec)), std::move(fields)};
}

std::vector<KindSchema> build_schema() {
  std::vector<KindSchema> s;
  {
    using Rec = TickRecord;
    s.push_back(
        make_kind<Rec>("tick", {POINTING_TLM_TICK_FIELDS(POINTING_TLM_ROW_SCALAR, POINTING_TLM_ROW_ARRAY)}));
  }
  {
    using Rec = ImuRecord;
    s.push_back(
        make_kind<Rec>("imu", {POINTING_TLM_IMU_FIELDS(POINTING_TLM_ROW_SCALAR, POINTING_TLM_ROW_ARRAY)}));
  }
  {
    using Rec = MagRecord;
    s.push_back(
        make_kind<Rec>("mag", {POINTING_TLM_MAG_FIELDS(POINTING_TLM_ROW_SCALAR, POINTING_TLM_ROW_ARRAY)}));
  }
  {
    using Rec = GpsRecord;
    s.push_back(
        make_kind<Rec>("gps", {POINTING_TLM_GPS_FIELDS(POINTING_TLM_ROW_SCALAR, POINTING_TLM_ROW_ARRAY)}));
  }
  {
    using Rec = ServoRecord;
    s.push_back(make_kind<Rec>("servo",
                               {POINTING_TLM_SERVO_FIELDS(POINTING_TLM_ROW_SCALAR, POINTING_TLM_ROW_ARRAY)}));
  }
  {
    using Rec = EventRecord;
    s.push_back(make_kind<Rec>("event",
                               {POINTING_TLM_EVENT_FIELDS(POINTING_TLM_ROW_SCALAR, POINTING_TLM_ROW_ARRAY)}));
  }
  return s;
}

template <typename T>
T load(const std::byte* p) noexcept {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

bool element_in_range(std::span<const std::byte> payload, const FieldDesc& f, std::size_t index) noexcept {
  const std::size_t size = field_type_size(f.type);
  if (size == 0 || index >= f.count) return false;
  return static_cast<std::size_t>(f.offset) + (index + 1) * size <= payload.size();
}

}  // namespace

std::size_t field_type_size(FieldType t) noexcept {
  switch (t) {
    case FieldType::i8:
    case FieldType::u8:
    case FieldType::boolean:
    case FieldType::text:
      return 1;
    case FieldType::i16:
    case FieldType::u16:
      return 2;
    case FieldType::i32:
    case FieldType::u32:
    case FieldType::f32:
      return 4;
    case FieldType::i64:
    case FieldType::u64:
    case FieldType::f64:
      return 8;
  }
  return 0;
}

std::string_view field_type_name(FieldType t) noexcept {
  switch (t) {
    case FieldType::i8:
      return "i8";
    case FieldType::u8:
      return "u8";
    case FieldType::i16:
      return "i16";
    case FieldType::u16:
      return "u16";
    case FieldType::i32:
      return "i32";
    case FieldType::u32:
      return "u32";
    case FieldType::i64:
      return "i64";
    case FieldType::u64:
      return "u64";
    case FieldType::f32:
      return "f32";
    case FieldType::f64:
      return "f64";
    case FieldType::boolean:
      return "bool";
    case FieldType::text:
      return "text";
  }
  return "unknown";
}

const FieldDesc* KindSchema::find(std::string_view field_name) const noexcept {
  for (const auto& f : fields) {
    if (f.name == field_name) return &f;
  }
  return nullptr;
}

const std::vector<KindSchema>& builtin_schema() {
  static const std::vector<KindSchema> schema = build_schema();
  return schema;
}

const KindSchema* find_kind(std::span<const KindSchema> schema, std::uint8_t kind) noexcept {
  for (const auto& k : schema) {
    if (k.kind == kind) return &k;
  }
  return nullptr;
}

std::string_view kind_name(RecordKind k) noexcept {
  switch (k) {
    case RecordKind::tick:
      return "tick";
    case RecordKind::imu:
      return "imu";
    case RecordKind::mag:
      return "mag";
    case RecordKind::gps:
      return "gps";
    case RecordKind::servo:
      return "servo";
    case RecordKind::event:
      return "event";
  }
  return "unknown";
}

bool read_field_as_int(std::span<const std::byte> payload, const FieldDesc& f, std::size_t index,
                       std::int64_t& out_signed, std::uint64_t& out_unsigned, bool& is_unsigned) noexcept {
  if (!element_in_range(payload, f, index)) return false;
  const std::byte* p = payload.data() + f.offset + index * field_type_size(f.type);
  is_unsigned = false;
  switch (f.type) {
    case FieldType::i8:
      out_signed = load<std::int8_t>(p);
      return true;
    case FieldType::i16:
      out_signed = load<std::int16_t>(p);
      return true;
    case FieldType::i32:
      out_signed = load<std::int32_t>(p);
      return true;
    case FieldType::i64:
      out_signed = load<std::int64_t>(p);
      return true;
    case FieldType::u8:
    case FieldType::boolean:
      out_unsigned = load<std::uint8_t>(p);
      break;
    case FieldType::u16:
      out_unsigned = load<std::uint16_t>(p);
      break;
    case FieldType::u32:
      out_unsigned = load<std::uint32_t>(p);
      break;
    case FieldType::u64:
      out_unsigned = load<std::uint64_t>(p);
      break;
    default:
      return false;
  }
  is_unsigned = true;
  return true;
}

bool read_field_as_double(std::span<const std::byte> payload, const FieldDesc& f, std::size_t index,
                          double& out) noexcept {
  if (!element_in_range(payload, f, index)) return false;
  const std::byte* p = payload.data() + f.offset + index * field_type_size(f.type);
  switch (f.type) {
    case FieldType::f32:
      out = static_cast<double>(load<float>(p));
      return true;
    case FieldType::f64:
      out = load<double>(p);
      return true;
    case FieldType::text:
      out = 0.0;
      return true;
    default:
      break;
  }
  std::int64_t s = 0;
  std::uint64_t u = 0;
  bool is_unsigned = false;
  if (!read_field_as_int(payload, f, index, s, u, is_unsigned)) return false;
  out = is_unsigned ? static_cast<double>(u) : static_cast<double>(s);
  return true;
}

std::string read_field_as_text(std::span<const std::byte> payload, const FieldDesc& f) {
  if (f.type != FieldType::text || static_cast<std::size_t>(f.offset) + f.count > payload.size()) return {};
  const char* p = reinterpret_cast<const char*>(payload.data() + f.offset);
  return std::string(p, strnlen(p, f.count));
}

}  // namespace pointing::telemetry
