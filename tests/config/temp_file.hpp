#pragma once
// A uniquely named temporary file with given contents, removed on destruction.
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace pointing::testing {

class TempFile {
 public:
  explicit TempFile(const std::string& contents, const std::string& suffix = ".toml") {
    std::string tmpl = "/tmp/pointing-test-XXXXXX" + suffix;
    int fd = ::mkstemps(tmpl.data(), static_cast<int>(suffix.size()));
    if (fd >= 0) ::close(fd);
    path_ = tmpl;
    std::ofstream(path_) << contents;
  }
  ~TempFile() { ::unlink(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace pointing::testing
