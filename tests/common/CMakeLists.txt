pointing_add_test(NAME common_tests SOURCES spsc_queue_test.cpp seqlock_test.cpp result_test.cpp angles_test.cpp write_all_test.cpp LIBS pointing_common)
pointing_add_benchmark(NAME common_bench SOURCES spsc_queue_bench.cpp LIBS pointing_common)
