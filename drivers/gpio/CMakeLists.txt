# pointing_gpio: libgpiod v1.6 lines (direction line, status LED, arm/inhibit input) and a fake.
add_library(pointing_gpio gpiod_line.cpp)
target_link_libraries(pointing_gpio PUBLIC pointing_options pointing_common PkgConfig::GPIOD)
