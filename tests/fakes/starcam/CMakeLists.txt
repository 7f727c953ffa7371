# pointing_fake_starcam: a star camera's lines, played on a PTY, for the driver tests and the bench.
add_library(pointing_fake_starcam starcam_lines.cpp)
target_link_libraries(pointing_fake_starcam PUBLIC pointing_options pointing_fake_serial)
