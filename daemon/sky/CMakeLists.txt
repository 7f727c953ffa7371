# pointing_sky: time scales, targets, observed places, WMM2025 and the observing plan (README.md).
add_library(pointing_sky
  atmosphere.cpp
  body_chain.cpp
  observed.cpp
  plan.cpp
  refraction_inputs.cpp
  target.cpp
  time_scales.cpp
  time_source.cpp
  tools.cpp
  tracker.cpp
  wmm.cpp)
target_link_libraries(pointing_sky PUBLIC pointing_common PkgConfig::ERFA PRIVATE pointing_options)
# The shipped coefficients; the daemon is given the path at run time (config), defaulting to this.
install(FILES data/WMM2025.COF DESTINATION share/pointingd)
