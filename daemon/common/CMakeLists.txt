# pointing_common: clocks, result type, lock-free queue and snapshot shared by every layer.
add_library(pointing_common INTERFACE)
target_link_libraries(pointing_common INTERFACE pointing_options Boost::boost Threads::Threads)
