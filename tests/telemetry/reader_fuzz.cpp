// libFuzzer target (clang preset "fuzz"): the log reader must survive any byte sequence (TLM-8).
#include <cstddef>
#include <cstdint>
#include <span>

#include "daemon/telemetry/reader.hpp"
#include "daemon/telemetry/schema.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace tlm = pointing::telemetry;
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  tlm::read_log_bytes(
      bytes, "fuzz.ptlm",
      [](const tlm::RecordView& r) {
        if (r.schema == nullptr) return;
        for (const auto& f : r.schema->fields) {  // decode every field the (fuzzed) header describes
          double v = 0;
          for (std::size_t i = 0; i < f.count && i < 64; ++i)
            (void)tlm::read_field_as_double(r.payload, f, i, v);
          (void)tlm::read_field_as_text(r.payload, f);
        }
      },
      nullptr);
  return 0;
}
