// GPIO lines: libgpiod open errors and the fake lines (GPIO-1 .. GPIO-3).
#include <gtest/gtest.h>

#include "drivers/gpio/fake_line.hpp"
#include "drivers/gpio/gpiod_line.hpp"

namespace gpio = pointing::drivers::gpio;

// GPIO-1: a chip that does not exist gives an error naming chip and line.
TEST(GpiodLine, NonexistentChipIsAClearError) {
  gpio::LineConfig c;
  c.chip = "gpiochip-does-not-exist";
  c.offset = 17;
  auto out = gpio::open_gpiod_output(c);
  ASSERT_FALSE(out);
  EXPECT_NE(out.error().find("gpiochip-does-not-exist"), std::string::npos) << out.error();
  EXPECT_NE(out.error().find("line 17"), std::string::npos);
  auto in = gpio::open_gpiod_input(c);
  ASSERT_FALSE(in);
  EXPECT_NE(in.error().find("gpiochip-does-not-exist"), std::string::npos);
  c.chip = "/dev/null";  // exists, not a GPIO chip
  EXPECT_FALSE(gpio::open_gpiod_output(c));
}

// GPIO-2: the fake output records levels in order and can fail.
TEST(FakeLine, OutputRecordsEdgesAndFails) {
  gpio::FakeOutputLine line;
  gpio::OutputLine& l = line;
  ASSERT_TRUE(l.set_active(true));
  ASSERT_TRUE(l.set_active(false));
  const auto e = line.edges();
  ASSERT_EQ(e.size(), 2U);
  EXPECT_TRUE(e[0].active);
  EXPECT_FALSE(e[1].active);
  EXPECT_LE(e[0].t_mono_ns, e[1].t_mono_ns);
  line.set_fail(true);
  const auto r = l.set_active(true);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), gpio::GpioError::io_error);
  EXPECT_FALSE(l.last_set_active());  // a failed write does not change the recorded level
}

// GPIO-3: the fake input (arm/inhibit) reads what the test drives.
TEST(FakeLine, InputFollowsDrive) {
  gpio::FakeInputLine line;
  gpio::InputLine& l = line;
  EXPECT_FALSE(*l.read_active());
  line.drive(true);
  EXPECT_TRUE(*l.read_active());
  line.set_fail(true);
  EXPECT_FALSE(l.read_active());
  EXPECT_STREQ(gpio::to_string(gpio::GpioError::io_error), "line I/O error");
}
