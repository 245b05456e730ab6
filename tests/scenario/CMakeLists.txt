hpp_add_gtest(scenario_test SOURCES scenario_test.cc scenario_faults_test.cc LIBS hpp_scenario GTest::gmock)
target_compile_definitions(scenario_test PRIVATE HPP_LAUNCH_DIR="${PROJECT_SOURCE_DIR}/launch")
