# Tests of bus/ (DDS-free). bus_suite.h holds the lockstep suite shared with tests/dds.
hpp_add_gtest(bus_test
  SOURCES in_process_bus_test.cc lifecycle_test.cc link_model_test.cc node_schedule_test.cc periodic_loop_test.cc
          stop_signal_test.cc arrival_runner_test.cc discovery_repair_test.cc
  LIBS hpp_bus GTest::gmock)

# Input checks, latency histogram and bus statistics (issue #7).
hpp_add_gtest(bus_stats_test
  SOURCES sample_validation_test.cc latency_histogram_test.cc reader_validation_test.cc
  LIBS hpp_bus GTest::gmock)
