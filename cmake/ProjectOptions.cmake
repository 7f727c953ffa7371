# Warnings are errors; sanitizers are a cache option so presets can switch them.
add_library(pointing_options INTERFACE)
target_compile_options(pointing_options INTERFACE
  -Wall -Wextra -Wpedantic -Werror -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wformat=2 -Wimplicit-fallthrough)
target_include_directories(pointing_options INTERFACE ${CMAKE_SOURCE_DIR})
target_compile_features(pointing_options INTERFACE cxx_std_20)
# GCC 12 at -O2/-O3 raises false -Wnull-dereference inside Boost.Asio 1.74 (scheduler.ipp), so that
# warning is not in the set above; and false -Wrestrict on `"literal" + std::string` inside
# libstdc++ (GCC bug 105329), so that one is switched off.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(pointing_options INTERFACE -Wno-restrict)
endif()
if(POINTING_BUILD_FUZZERS)
  # Instrument every library for coverage, so the fuzzers see the code they call (the fuzzer
  # binaries themselves add -fsanitize=fuzzer for libFuzzer's main).
  target_compile_options(pointing_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  target_link_options(pointing_options INTERFACE -fsanitize=address,undefined)
endif()
if(POINTING_SANITIZE)
  target_compile_options(pointing_options INTERFACE -fsanitize=${POINTING_SANITIZE} -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=all)
  target_link_options(pointing_options INTERFACE -fsanitize=${POINTING_SANITIZE})
  # ThreadSanitizer does not model std::atomic_thread_fence, and GCC 12 warns at every fence it
  # inlines, Boost.Asio's included. The fences stay (the seqlock's ordering on the Pi rests on
  # them); what TSan cannot see through one it may report as a race, which is then read by hand.
  if(POINTING_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(pointing_options INTERFACE -Wno-tsan)
  endif()
endif()

# pointing_add_test(NAME name SOURCES a.cpp b.cpp LIBS lib...): one gtest binary, one CTest entry.
function(pointing_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT POINTING_BUILD_TESTS)
    return()
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE pointing_options ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(POINTING_SANITIZE)
    # Instrumented programs run several times slower (TSan 5 to 15 times); timeouts are for native.
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * 5")
  elseif(CMAKE_CROSSCOMPILING_EMULATOR)
    # Under qemu-user every instruction is translated: the estimator's seeded simulations run about
    # ten times slower than on the build machine.
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * 10")
  endif()
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "POINTING_SHARED_DIR=${POINTING_SHARED_DIR};POINTING_SOURCE_DIR=${CMAKE_SOURCE_DIR};POINTING_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
  if(T_LABELS)
    set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

# pointing_add_benchmark(NAME name SOURCES ... LIBS ...): a Google Benchmark binary in build/bin.
function(pointing_add_benchmark)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT POINTING_BUILD_TESTS)
    return()
  endif()
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE pointing_options ${B_LIBS} benchmark::benchmark benchmark::benchmark_main)
endfunction()

# pointing_add_fuzzer(NAME name SOURCES ... LIBS ...): a libFuzzer target, built only with clang.
function(pointing_add_fuzzer)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT POINTING_BUILD_FUZZERS)
    return()
  endif()
  add_executable(${F_NAME} ${F_SOURCES})
  target_compile_options(${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${F_NAME} PRIVATE pointing_options ${F_LIBS})
endfunction()
