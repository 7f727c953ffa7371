# libFuzzer target for the Dynamixel Protocol 1.0 and 2.0 stream decoders. The codec sources are
# compiled into the target so libFuzzer's coverage instrumentation reaches them.
pointing_add_fuzzer(NAME fuzz_dynamixel_decoders
  SOURCES fuzz_dynamixel_decoders.cpp
          ${CMAKE_SOURCE_DIR}/drivers/servo/dynamixel/protocol1.cpp
          ${CMAKE_SOURCE_DIR}/drivers/servo/dynamixel/protocol2.cpp
  LIBS pointing_common)
