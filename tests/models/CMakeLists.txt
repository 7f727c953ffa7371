# Simulation models (servo plants, sensor noise, payload disturbance) with datasheet/paper sources.
foreach(dir servo sensors disturbance)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
