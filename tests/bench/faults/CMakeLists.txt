# pointing-fault-campaign (README.md of tests/bench, "The fault campaign"): every named fault flown
# through the real daemon, into build/bin; scripts/bench.sh --scenario faults runs it.
add_executable(pointing-fault-campaign campaign_main.cpp fault_catalog.cpp fault_flight.cpp)
target_link_libraries(pointing-fault-campaign PRIVATE pointing_options pointing_bench_host nlohmann_json::nlohmann_json
                      fmt::fmt Threads::Threads)
# The catalog is a list of designated initializers naming only the fields each fault sets.
target_compile_options(pointing-fault-campaign PRIVATE -Wno-missing-field-initializers)
target_compile_definitions(pointing-fault-campaign PRIVATE POINTING_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Heavy (≈ 8-12 min of real-time flights): the default campaign; fails unless its JSON list has at
# least 20 entries and every one passed (check_campaign.cmake).
if(POINTING_BUILD_TESTS)
  add_test(NAME bench_fault_campaign
           COMMAND ${CMAKE_COMMAND} -DCAMPAIGN=$<TARGET_FILE:pointing-fault-campaign>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/campaign -DMIN_FAULTS=30
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_campaign.cmake)
  set_tests_properties(bench_fault_campaign PROPERTIES LABELS heavy RUN_SERIAL TRUE TIMEOUT 1200)
  add_dependencies(pointing-fault-campaign pointingd pointingctl)
endif()
