# pointing_samples: the plain, timestamped sample and command structs drivers hand to the daemon.
add_library(pointing_samples INTERFACE)
target_link_libraries(pointing_samples INTERFACE pointing_common)
