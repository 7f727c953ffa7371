# Tests, benchmarks, fakes, models and the bench. Each folder owns its CMakeLists.txt; folders that
# have not landed yet are skipped.
foreach(dir common fakes models config status app
            i2c servo gps gpio sky estimate control telemetry eval bench fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
