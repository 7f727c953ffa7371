# pointing_servo: Dynamixel Protocol 1.0/2.0 codecs, Asio transaction layer, MX-28 driver, and the
# sysfs PWM elevation servo. See README.md for requirements and the tests that verify them.
add_library(pointing_servo
  dynamixel/protocol1.cpp
  dynamixel/protocol2.cpp
  dynamixel/instructions.cpp
  dynamixel/status_errors.cpp
  dynamixel/bus.cpp
  dynamixel/mx28_units.cpp
  dynamixel/mx28.cpp
  pwm/sysfs_pwm.cpp
  pwm/pwm_servo.cpp)
target_link_libraries(pointing_servo PUBLIC pointing_options pointing_common pointing_samples pointing_gpio)
