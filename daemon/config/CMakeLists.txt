# pointing_config: the TOML file → typed, validated structs.
add_library(pointing_config config_reader.cpp load_config.cpp)
target_link_libraries(pointing_config PUBLIC pointing_common PRIVATE PkgConfig::TOMLPP fmt::fmt)
