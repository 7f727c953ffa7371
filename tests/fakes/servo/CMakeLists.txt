# pointing_fake_servo: FakeMx28 (Dynamixel MX-28 on a PTY, Protocol 1.0 or 2.0) and FakeSysfsPwm
# (a fake /sys/class/pwm tree). Used by tests/servo and by the bench's world model.
add_library(pointing_fake_servo fake_mx28.cpp fake_sysfs_pwm.cpp)
target_link_libraries(pointing_fake_servo PUBLIC pointing_options util)
