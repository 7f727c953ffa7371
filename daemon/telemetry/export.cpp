#include "daemon/telemetry/export.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <map>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "daemon/telemetry/reader.hpp"
#include "daemon/telemetry/schema.hpp"

namespace pointing::telemetry {
namespace {

// Fields every kind opens with; without --fields they are shown once, unprefixed.
const std::set<std::string> kCommonFields{"t_mono_ns", "utc_ns", "utc_source"};

struct Column {
  std::string label;
  std::string kind;  // empty: any kind
  std::string field;
  int index = -1;          // -1: whole field (JSON array / scalar)
  bool selective = false;  // selects which records are printed (not a stamp shared by all kinds)
};

// Kind name -> field name -> element count, the union over all files' headers.
using Catalogue = std::map<std::string, std::vector<std::pair<std::string, std::uint16_t>>>;

void add_kind(Catalogue& cat, std::vector<std::string>& order, const KindSchema& k) {
  auto [it, inserted] = cat.try_emplace(k.name);
  if (inserted) order.push_back(k.name);
  for (const auto& f : k.fields) {
    const bool known =
        std::any_of(it->second.begin(), it->second.end(), [&](auto& p) { return p.first == f.name; });
    if (!known) it->second.emplace_back(f.name, f.type == FieldType::text ? std::uint16_t{1} : f.count);
  }
}

std::uint16_t count_of(const Catalogue& cat, const std::string& kind, const std::string& field) {
  for (const auto& [k, fields] : cat) {
    if (!kind.empty() && k != kind) continue;
    for (const auto& [name, count] : fields)
      if (name == field) return count;
  }
  return 0;
}

// Expands one --fields selector into columns; false if it names nothing.
bool resolve(const std::string& sel, const Catalogue& cat, ExportFormat format, std::vector<Column>& out) {
  Column c;
  c.label = sel;
  std::string rest = sel;
  if (const auto dot = rest.find('.'); dot != std::string::npos) {
    c.kind = rest.substr(0, dot);
    rest = rest.substr(dot + 1);
  }
  if (const auto br = rest.find('['); br != std::string::npos && rest.back() == ']') {
    int idx = -1;
    const auto r = std::from_chars(rest.data() + br + 1, rest.data() + rest.size() - 1, idx);
    if (r.ec != std::errc{} || idx < 0) return false;
    c.index = idx;
    rest = rest.substr(0, br);
  }
  c.field = rest;
  const std::uint16_t count = count_of(cat, c.kind, c.field);
  if (count == 0 || (c.index >= 0 && c.index >= count)) return false;
  c.selective = !(c.kind.empty() && kCommonFields.count(c.field) != 0);
  if (format == ExportFormat::csv && c.index < 0 && count > 1) {
    for (int i = 0; i < count; ++i) {
      Column e = c;
      e.index = i;
      e.label = fmt::format("{}[{}]", sel, i);
      out.push_back(e);
    }
  } else {
    out.push_back(c);
  }
  return true;
}

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += '"';
    q += ch;
  }
  return q + "\"";
}

std::string element_text(const RecordView& r, const FieldDesc& f, std::size_t i) {
  if (f.type == FieldType::text) return read_field_as_text(r.payload, f);
  std::int64_t s = 0;
  std::uint64_t u = 0;
  bool is_unsigned = false;
  if (read_field_as_int(r.payload, f, i, s, u, is_unsigned))
    return is_unsigned ? fmt::format("{}", u) : fmt::format("{}", s);
  double d = 0.0;
  if (!read_field_as_double(r.payload, f, i, d)) return {};
  if (f.type == FieldType::f32) return fmt::format("{}", static_cast<float>(d));  // shortest round-trip
  return fmt::format("{}", d);
}

nlohmann::json element_json(const RecordView& r, const FieldDesc& f, std::size_t i) {
  std::int64_t s = 0;
  std::uint64_t u = 0;
  bool is_unsigned = false;
  if (read_field_as_int(r.payload, f, i, s, u, is_unsigned))
    return is_unsigned ? nlohmann::json(u) : nlohmann::json(s);
  double d = 0.0;
  if (!read_field_as_double(r.payload, f, i, d)) return nullptr;
  return d;
}

nlohmann::json field_json(const RecordView& r, const FieldDesc& f, int index) {
  if (f.type == FieldType::text) return read_field_as_text(r.payload, f);
  if (index >= 0) return element_json(r, f, static_cast<std::size_t>(index));
  if (f.count == 1) return element_json(r, f, 0);
  auto arr = nlohmann::json::array();
  for (std::size_t i = 0; i < f.count; ++i) arr.push_back(element_json(r, f, i));
  return arr;
}

bool column_applies(const Column& c, const RecordView& r) {
  return r.schema != nullptr && (c.kind.empty() || c.kind == r.schema->name) &&
         r.schema->find(c.field) != nullptr;
}

bool utc_in_range(const RecordView& r, std::optional<std::int64_t> from, std::optional<std::int64_t> to) {
  if (!from && !to) return true;
  const FieldDesc* utc = r.schema->find("utc_ns");
  const FieldDesc* src = r.schema->find("utc_source");
  double source = 0.0;
  if (utc == nullptr || src == nullptr || !read_field_as_double(r.payload, *src, 0, source) || source == 0.0)
    return false;
  std::int64_t t = 0;
  std::uint64_t u = 0;
  bool is_unsigned = false;
  if (!read_field_as_int(r.payload, *utc, 0, t, u, is_unsigned) || is_unsigned) return false;
  return (!from || t >= *from) && (!to || t <= *to);
}

}  // namespace

int run_log_export(const std::vector<std::string>& files, ExportFormat format,
                   const std::vector<std::string>& fields, std::optional<std::int64_t> from_utc_ns,
                   std::optional<std::int64_t> to_utc_ns, std::ostream& out, std::ostream& err) {
  int rc = 0;
  Catalogue cat;
  std::vector<std::string> kind_order;
  for (const auto& f : files) {
    std::string error;
    if (auto h = read_log_header(f, error)) {
      for (const auto& k : h->kinds) add_kind(cat, kind_order, k);
    }  // an unreadable file is reported (and sets rc) when the records are read below
  }
  for (const auto& k : builtin_schema()) add_kind(cat, kind_order, k);  // damaged headers fall back to it

  std::vector<Column> columns;
  if (fields.empty()) {
    for (const auto& name : kCommonFields)
      resolve(name, cat, format, columns);  // t_mono_ns, utc_ns, utc_source
    for (const auto& kind : kind_order)
      for (const auto& [field, count] : cat.at(kind))
        if (kCommonFields.count(field) == 0) resolve(kind + "." + field, cat, format, columns);
  } else {
    for (const auto& sel : fields) {
      if (!resolve(sel, cat, format, columns)) {
        err << "unknown field '" << sel << "' (not in any file's field tables)\n";
        return 2;
      }
    }
  }
  const bool any_selective =
      std::any_of(columns.begin(), columns.end(), [](const Column& c) { return c.selective; });

  if (format == ExportFormat::csv) {
    out << "kind,seq";
    for (const auto& c : columns) out << ',' << csv_quote(c.label);
    out << '\n';
  }

  auto on_record = [&](const RecordView& r) {
    if (r.schema == nullptr) return;
    bool wanted = !any_selective;
    for (const auto& c : columns) wanted = wanted || (c.selective && column_applies(c, r));
    if (!wanted || !utc_in_range(r, from_utc_ns, to_utc_ns)) return;
    if (format == ExportFormat::csv) {
      out << r.schema->name << ',' << r.seq;
      for (const auto& c : columns) {
        out << ',';
        if (!column_applies(c, r)) continue;
        const FieldDesc& f = *r.schema->find(c.field);
        out << csv_quote(element_text(r, f, static_cast<std::size_t>(std::max(c.index, 0))));
      }
      out << '\n';
    } else {
      nlohmann::json j;
      j["kind"] = r.schema->name;
      j["seq"] = r.seq;
      for (const auto& c : columns) {
        if (!column_applies(c, r)) continue;
        j[c.index >= 0 || !c.kind.empty() ? c.label : c.field] =
            field_json(r, *r.schema->find(c.field), c.index);
      }
      out << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    }
  };
  auto on_warning = [&](const ReadWarning& w) {
    err << "warning: " << to_string(w) << '\n';
    if (w.message.rfind("cannot read", 0) == 0) rc = 1;
  };
  read_log_files(files, on_record, on_warning);
  return rc;
}

std::optional<std::int64_t> parse_utc_time(std::string_view text) {
  auto digits = [](std::string_view s, std::size_t pos, std::size_t n, int& v) {
    if (pos + n > s.size()) return false;
    v = 0;
    for (std::size_t i = pos; i < pos + n; ++i) {
      if (s[i] < '0' || s[i] > '9') return false;
      v = v * 10 + (s[i] - '0');
    }
    return true;
  };
  // Fraction ".ddd" starting at pos -> ns; advances pos.
  auto fraction = [](std::string_view s, std::size_t& pos, std::int64_t& ns) {
    ns = 0;
    if (pos >= s.size() || s[pos] != '.') return true;
    ++pos;
    std::size_t n = 0;
    std::int64_t scale = 100'000'000;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') {
      if (n < 9) ns += (s[pos] - '0') * scale;
      scale /= 10;
      ++pos;
      ++n;
    }
    return n > 0;
  };
  if (text.empty()) return std::nullopt;

  const bool numeric =
      text.find_first_not_of("0123456789.", text[0] == '-' ? 1 : 0) == std::string_view::npos;
  if (numeric) {
    const bool neg = text[0] == '-';
    std::string_view s = neg ? text.substr(1) : text;
    std::int64_t secs = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), secs);
    if (r.ec != std::errc{} || r.ptr == s.data() || secs > 9'000'000'000LL) return std::nullopt;
    std::size_t pos = static_cast<std::size_t>(r.ptr - s.data());
    std::int64_t ns = 0;
    if (!fraction(s, pos, ns) || pos != s.size()) return std::nullopt;
    const std::int64_t t = secs * 1'000'000'000LL + ns;
    return neg ? -t : t;
  }

  int y = 0, mo = 0, d = 0, h = 0, mi = 0, sec = 0;
  if (!digits(text, 0, 4, y) || text.size() < 10 || text[4] != '-' || !digits(text, 5, 2, mo) ||
      text[7] != '-' || !digits(text, 8, 2, d))
    return std::nullopt;
  std::size_t pos = 10;
  std::int64_t frac_ns = 0;
  if (pos < text.size() && (text[pos] == 'T' || text[pos] == ' ')) {
    if (!digits(text, pos + 1, 2, h) || pos + 3 >= text.size() || text[pos + 3] != ':' ||
        !digits(text, pos + 4, 2, mi))
      return std::nullopt;
    pos += 6;
    if (pos < text.size() && text[pos] == ':') {
      if (!digits(text, pos + 1, 2, sec)) return std::nullopt;
      pos += 3;
      if (!fraction(text, pos, frac_ns)) return std::nullopt;
    }
  }
  std::int64_t offset_s = 0;
  if (pos < text.size()) {
    if (text[pos] == 'Z' && pos + 1 == text.size()) {
      pos += 1;
    } else if (text[pos] == '+' || text[pos] == '-') {
      int oh = 0, om = 0;
      if (!digits(text, pos + 1, 2, oh) || pos + 6 != text.size() || text[pos + 3] != ':' ||
          !digits(text, pos + 4, 2, om) || oh > 23 || om > 59)
        return std::nullopt;
      offset_s = (text[pos] == '+' ? 1 : -1) * (oh * 3600 + om * 60);
      pos = text.size();
    } else {
      return std::nullopt;
    }
  }
  using namespace std::chrono;
  const year_month_day ymd{year{y}, month{static_cast<unsigned>(mo)}, day{static_cast<unsigned>(d)}};
  if (!ymd.ok() || h > 23 || mi > 59 || sec > 60) return std::nullopt;  // 60: a leap second as written
  const std::int64_t days = sys_days{ymd}.time_since_epoch().count();
  const std::int64_t secs = days * 86400 + h * 3600 + mi * 60 + sec - offset_s;
  return secs * 1'000'000'000LL + frac_ns;
}

}  // namespace pointing::telemetry
