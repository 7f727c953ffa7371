# pointing_starcam: the star camera's line protocol and its serial / Unix-socket link.
add_library(pointing_starcam starcam_parser.cpp starcam_source.cpp)
target_link_libraries(pointing_starcam PUBLIC pointing_options pointing_samples pointing_stream_link
                                               pointing_common Boost::boost)

