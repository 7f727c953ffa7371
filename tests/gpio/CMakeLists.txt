# GPIO tests: libgpiod open errors (no gpio-sim here) and the fake lines the bus tests use.
pointing_add_test(NAME gpio_test SOURCES test_gpio.cpp LIBS pointing_gpio)
