hpp_add_gtest(scenario_test SOURCES scenario_test.cc scenario_faults_test.cc LIBS hpp_scenario GTest::gmock)
target_compile_definitions(scenario_test PRIVATE HPP_LAUNCH_DIR="${PROJECT_SOURCE_DIR}/launch")
# The process-fault schedule (kill / restart, issue #16) and the absence windows it gives the
# nodes through host/topology.h.
hpp_add_gtest(fault_schedule_test SOURCES fault_schedule_test.cc LIBS hpp_host GTest::gmock)
