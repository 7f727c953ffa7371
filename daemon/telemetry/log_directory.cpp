#include "daemon/telemetry/log_directory.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>

namespace pointing::telemetry {

namespace fs = std::filesystem;

std::string log_file_name(const std::string& prefix, std::uint32_t run, std::uint32_t part) {
  return fmt::format("{}_{:06}_{:04}.ptlm", prefix, run, part);
}

std::optional<LogFileEntry> parse_log_file_name(const std::string& prefix, const std::string& name) {
  // <prefix>_RRRRRR_PPPP.ptlm (more digits allowed once a counter outgrows its width)
  const std::string ext = ".ptlm";
  if (name.size() < prefix.size() + 1 + 1 + 1 + 1 + ext.size() ||
      name.compare(0, prefix.size(), prefix) != 0 || name[prefix.size()] != '_' ||
      name.compare(name.size() - ext.size(), ext.size(), ext) != 0) {
    return std::nullopt;
  }
  const char* p = name.data() + prefix.size() + 1;
  const char* end = name.data() + name.size() - ext.size();
  LogFileEntry e;
  auto r1 = std::from_chars(p, end, e.run);
  if (r1.ec != std::errc{} || r1.ptr == p || r1.ptr == end || *r1.ptr != '_') return std::nullopt;
  auto r2 = std::from_chars(r1.ptr + 1, end, e.part);
  if (r2.ec != std::errc{} || r2.ptr != end || r2.ptr == r1.ptr + 1) return std::nullopt;
  return e;
}

std::vector<LogFileEntry> list_log_files(const std::string& dir, const std::string& prefix, int& errno_out) {
  std::vector<LogFileEntry> out;
  errno_out = 0;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) {
    errno_out = ec.value();
    return out;
  }
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    auto e = parse_log_file_name(prefix, it->path().filename().string());
    if (!e) continue;
    std::error_code size_ec;
    const auto size = it->file_size(size_ec);
    e->size_bytes = size_ec ? 0 : size;
    e->path = it->path().string();
    out.push_back(std::move(*e));
  }
  std::sort(out.begin(), out.end(), [](const LogFileEntry& a, const LogFileEntry& b) {
    return a.run != b.run ? a.run < b.run : a.part < b.part;
  });
  return out;
}

std::optional<std::uint64_t> free_space_bytes(const std::string& dir, int& errno_out) {
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) != 0) {
    errno_out = errno;
    return std::nullopt;
  }
  errno_out = 0;
  return static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
}

}  // namespace pointing::telemetry
