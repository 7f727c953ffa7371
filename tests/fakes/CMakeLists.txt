# Fake devices that behave like the real chips/servos at their own boundary (register by register,
# byte by byte). The driver tests and the bench share them.
foreach(dir common i2c servo gps starcam)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
