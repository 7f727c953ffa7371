# pointing_samples: the plain, timestamped sample and command structs drivers hand to the daemon.
add_library(pointing_samples INTERFACE)
target_link_libraries(pointing_samples INTERFACE pointing_common)

# pointing_stream_link: a serial port or Unix socket byte stream, reopened with back-off.
add_library(pointing_stream_link stream_link.cpp)
target_link_libraries(pointing_stream_link PUBLIC pointing_options pointing_common Boost::boost)
# Boost.Asio 1.74 trips GCC 12's -Wnull-dereference at -O2 (see drivers/gps/CMakeLists.txt).
set_source_files_properties(stream_link.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
