# pointing_fake_serial: a serial device's far end on a PTY, under the GPS and star camera fakes.
add_library(pointing_fake_serial fake_serial_pty.cpp)
target_link_libraries(pointing_fake_serial PUBLIC pointing_options util)
