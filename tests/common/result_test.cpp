#include "daemon/common/result.hpp"

#include <gtest/gtest.h>

#include <string>

namespace pointing {
namespace {

enum class Err { nack, timeout };

Result<int, Err> half(int v) {
  if (v % 2) return Unexpected{Err::nack};
  return v / 2;
}

TEST(Result, HoldsValueOrError) {
  auto ok = half(8);
  ASSERT_TRUE(ok);
  EXPECT_EQ(*ok, 4);
  auto bad = half(3);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error(), Err::nack);
  Result<void, std::string> v;
  EXPECT_TRUE(v);
  Result<void, std::string> e = Unexpected{std::string("bus")};
  EXPECT_FALSE(e);
  EXPECT_EQ(e.error(), "bus");
}

}  // namespace
}  // namespace pointing
