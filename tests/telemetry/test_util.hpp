#pragma once
// Helpers shared by the telemetry tests: scratch directories and reading everything back.
#include <stdlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "daemon/telemetry/log_directory.hpp"
#include "daemon/telemetry/reader.hpp"

namespace pointing::telemetry::test {

class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "tlm_test_XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data());
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

inline std::vector<std::string> log_paths(const std::string& dir, const std::string& prefix = "tlm") {
  int err = 0;
  std::vector<std::string> out;
  for (const auto& e : list_log_files(dir, prefix, err)) out.push_back(e.path);
  return out;
}

struct ReadBack {
  std::vector<std::uint32_t> seqs;
  std::vector<std::uint8_t> kinds;
  std::vector<std::int64_t> t_mono_ns;
  std::vector<ReadWarning> warnings;
  ReadSummary summary;
};

inline ReadBack read_all(const std::vector<std::string>& paths) {
  ReadBack rb;
  rb.summary = read_log_files(
      paths,
      [&](const RecordView& r) {
        rb.seqs.push_back(r.seq);
        rb.kinds.push_back(r.kind);
        std::int64_t t = 0;
        if (r.payload.size() >= 8) std::memcpy(&t, r.payload.data(), 8);
        rb.t_mono_ns.push_back(t);
      },
      [&](const ReadWarning& w) { rb.warnings.push_back(w); });
  return rb;
}

inline std::vector<std::byte> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> b(c.size());
  std::memcpy(b.data(), c.data(), c.size());
  return b;
}

inline std::string bin_dir() {
  if (const char* d = std::getenv("POINTING_BIN_DIR")) return d;
  return (std::filesystem::canonical("/proc/self/exe").parent_path().parent_path() / "bin").string();
}

}  // namespace pointing::telemetry::test
