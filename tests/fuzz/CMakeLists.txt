# Robustness of the scenario loader (issue #7).
#
# scenario_mutation_test (always, g++, label unit): deterministic mutations of the shipped
# scenarios must parse or fail with hpp::ConfigError naming "fuzz.yaml:<line>".
#
# scenario_fuzzer (only with -DHPP_FUZZ=ON and clang++): libFuzzer target for ParseScenario,
# built and run by bench/fuzz_scenario.sh in its own build dir (build-fuzz). The sanitizer and
# coverage flags come from that script (CMAKE_CXX_FLAGS), so every library the target links is
# instrumented; this file only adds the fuzzer's own link flag.
option(HPP_FUZZ "Build the libFuzzer target for the scenario loader (needs clang++)" OFF)

hpp_add_gtest(scenario_mutation_test SOURCES scenario_mutation_test.cc LIBS hpp_scenario GTest::gmock)
target_compile_definitions(scenario_mutation_test PRIVATE HPP_LAUNCH_DIR="${PROJECT_SOURCE_DIR}/launch")

if(HPP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HPP_FUZZ=ON needs clang++ (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_executable(scenario_fuzzer scenario_fuzzer.cc)
  target_link_libraries(scenario_fuzzer PRIVATE hpp_scenario hpp_warnings)
  target_compile_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
  set_target_properties(scenario_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
