// SKY-3: target text forms and range checks.
#include <gtest/gtest.h>

#include "daemon/sky/target.hpp"

namespace pointing::sky {
namespace {

TEST(Target, ParseRaDegreesAndHours) {
  EXPECT_DOUBLE_EQ(*parse_ra("86.269"), 86.269);
  EXPECT_NEAR(*parse_ra("5h45m04.56s"), 15.0 * (5 + 45 / 60.0 + 4.56 / 3600.0), 1e-12);
  EXPECT_NEAR(*parse_ra("05:45:04.56"), 15.0 * (5 + 45 / 60.0 + 4.56 / 3600.0), 1e-12);
  EXPECT_NEAR(*parse_ra("6 45 08.9"), 15.0 * (6 + 45 / 60.0 + 8.9 / 3600.0), 1e-12);
  EXPECT_NEAR(*parse_ra("5h45.5m"), 15.0 * (5 + 45.5 / 60.0), 1e-12);
}

TEST(Target, ParseRaErrorsSayWhy) {
  EXPECT_NE(parse_ra("360").error().find("[0, 360)"), std::string::npos);
  EXPECT_NE(parse_ra("24:00:00").error().find("below 24"), std::string::npos);
  EXPECT_NE(parse_ra("5:61:00").error().find("below 60"), std::string::npos);
  EXPECT_NE(parse_ra("abc").error().find("RA 'abc'"), std::string::npos);
  EXPECT_FALSE(parse_ra("-5:00:00").has_value());
  EXPECT_FALSE(parse_ra("").has_value());
}

TEST(Target, ParseDec) {
  EXPECT_DOUBLE_EQ(*parse_dec("-16.7161"), -16.7161);
  EXPECT_NEAR(*parse_dec("+23d23m24s"), 23 + 23 / 60.0 + 24 / 3600.0, 1e-12);
  EXPECT_NEAR(*parse_dec("-16:42:58"), -(16 + 42 / 60.0 + 58 / 3600.0), 1e-12);
  EXPECT_NEAR(*parse_dec("-00:30:00"), -0.5, 1e-12);  // the sign covers the whole value
  EXPECT_NEAR(*parse_dec("23\xC2\xB0"
                         "23'24\""),
              23 + 23 / 60.0 + 24 / 3600.0, 1e-12);
  EXPECT_NE(parse_dec("91").error().find("[-90, 90]"), std::string::npos);
  EXPECT_FALSE(parse_dec("10:20:30:40").has_value());
  EXPECT_FALSE(parse_dec("1-2").has_value());
}

TEST(Target, ParseBody) {
  EXPECT_EQ(*parse_body("Moon"), Body::moon);
  EXPECT_EQ(*parse_body("NEPTUNE"), Body::neptune);
  EXPECT_EQ(*parse_body(" sun "), Body::sun);
  EXPECT_FALSE(parse_body("pluto").has_value());
  EXPECT_FALSE(parse_body("earth").has_value());
  EXPECT_NE(parse_body("vulcan").error().find("vulcan"), std::string::npos);
  EXPECT_STREQ(to_string(Body::jupiter), "jupiter");
}

TEST(Target, Validate) {
  EXPECT_TRUE(validate(TargetSpec::icrs(10, 20)).has_value());
  EXPECT_FALSE(validate(TargetSpec::icrs(-1, 20)).has_value());
  EXPECT_FALSE(validate(TargetSpec::apparent(10, 91)).has_value());
  TargetSpec t = TargetSpec::icrs(10, 20);
  t.parallax_mas = -1.0;
  EXPECT_NE(validate(t).error().find("parallax"), std::string::npos);
  EXPECT_TRUE(validate(TargetSpec::fixed(359.9, 85)).has_value());
  EXPECT_FALSE(validate(TargetSpec::stowed(360, 0)).has_value());
}

}  // namespace
}  // namespace pointing::sky
