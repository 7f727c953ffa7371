#pragma once
// Helpers for the sky tests: test-data paths and angular errors.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "daemon/sky/observed.hpp"

namespace pointing::sky::test {

inline std::string source_dir() {
  const char* s = std::getenv("POINTING_SOURCE_DIR");
  return s ? s : POINTING_SKY_SOURCE_DIR_FALLBACK;
}

inline std::string data_path(const std::string& name) { return source_dir() + "/tests/data/sky/" + name; }

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline double sep_arcsec(double az1, double el1, double az2, double el2) {
  return separation_deg(az1, el1, az2, el2) * 3600.0;
}

constexpr std::int64_t kNsPerS = 1'000'000'000LL;

}  // namespace pointing::sky::test
