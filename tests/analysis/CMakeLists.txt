hpp_add_gtest(analysis_test SOURCES loop_analysis_test.cc LIBS hpp_analysis GTest::gmock)
hpp_add_gtest(discrete_loop_test SOURCES discrete_loop_test.cc LIBS hpp_analysis)
hpp_add_gtest(wt_uncertainty_test SOURCES wt_uncertainty_test.cc LIBS hpp_analysis)

# hpp_analyze end to end: the reference scenario runs (no plots) with exit status 0, writes its
# files and reaches the expected verdicts (check_reference_run.py); bad input exits 2 with a
# message naming the problem.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_scenario ${PROJECT_SOURCE_DIR}/launch/benchmark_wpp_ess.yaml)
add_test(NAME hpp_analyze.runs_reference_scenario
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_reference_run.py $<TARGET_FILE:hpp_analyze>
                 ${_scenario} ${CMAKE_CURRENT_BINARY_DIR}/hpp_analyze_out)
set_tests_properties(hpp_analyze.runs_reference_scenario PROPERTIES LABELS unit)
set(_expect_error sh ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
add_test(NAME hpp_analyze.bad_plant COMMAND ${_expect_error} "--plant: xyz not in" $<TARGET_FILE:hpp_analyze> ${_scenario} --plant xyz)
add_test(NAME hpp_analyze.bad_delay COMMAND ${_expect_error} "--delay needs T1,T2" $<TARGET_FILE:hpp_analyze> ${_scenario} --no-plots
         --out ${CMAKE_CURRENT_BINARY_DIR}/hpp_analyze_bad --delay 2,1)
add_test(NAME hpp_analyze.bad_override COMMAND ${_expect_error} "omega_c_rad_s" $<TARGET_FILE:hpp_analyze> ${_scenario}
         --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/hpp_analyze_bad --set plants.wpp.frob.omega_c_rad_s=-3)
add_test(NAME hpp_analyze.missing_scenario COMMAND ${_expect_error} "scenario: File does not exist" $<TARGET_FILE:hpp_analyze> /nonexistent.yaml)
add_test(NAME hpp_analyze.bad_dispatch COMMAND ${_expect_error} "--hppc-dispatch needs three weights" $<TARGET_FILE:hpp_analyze>
         ${_scenario} --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/hpp_analyze_bad --hppc-dispatch 0,0,0)
set_tests_properties(hpp_analyze.bad_plant hpp_analyze.bad_delay hpp_analyze.bad_override hpp_analyze.missing_scenario
                     hpp_analyze.bad_dispatch PROPERTIES LABELS unit)
