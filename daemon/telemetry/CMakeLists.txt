# pointing_telemetry: record schema, on-disk format, the logger thread and the reader/exporter.
add_library(pointing_telemetry
  records.cpp schema.cpp crc32.cpp format.cpp file_io.cpp log_directory.cpp logger.cpp reader.cpp export.cpp)
target_link_libraries(pointing_telemetry
  PUBLIC pointing_options pointing_common pointing_samples
  PRIVATE spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)
