# Tests of the launcher's process supervisor, progress display and plotting script.
hpp_add_gtest(launch_supervisor_test
  SOURCES process_supervisor_test.cc progress_test.cc
  LIBS hpp_supervisor GTest::gmock)

# Merge of the per-node statistics files into summary.json (issue #7).
hpp_add_gtest(node_stats_test SOURCES node_stats_test.cc LIBS hpp_record GTest::gmock)
hpp_add_gtest(two_workers_test SOURCES two_workers_test.cc LIBS hpp_record GTest::gmock)

# plot_run.py runs on Debian's python3 (/usr/bin/python3 with python3-matplotlib), not on a
# python3 that happens to be first on PATH. The test exits 77 (skipped) without matplotlib.
find_program(HPP_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(HPP_SYSTEM_PYTHON3)
  set(_plot_test ${CMAKE_CURRENT_SOURCE_DIR}/plot_run_test.py)
  set(_plot_script ${CMAKE_CURRENT_SOURCE_DIR}/../../launch/plot_run.py)
  foreach(_case full partial compare functions gzip)
    add_test(NAME plot_run_${_case}
      COMMAND ${HPP_SYSTEM_PYTHON3} ${_plot_test} --case ${_case} --script ${_plot_script}
              --work ${CMAKE_CURRENT_BINARY_DIR}/plot_run_${_case})
    set_tests_properties(plot_run_${_case} PROPERTIES SKIP_RETURN_CODE 77 LABELS unit TIMEOUT 60)
  endforeach()
else()
  message(STATUS "tests/launch: /usr/bin/python3 not found, plot_run tests not registered")
endif()

# summary.json: the Nordic compliance and stability blocks (from series and through a recorder).
hpp_add_gtest(run_summary_test SOURCES run_summary_test.cc LIBS hpp_record GTest::gmock)
target_compile_definitions(run_summary_test PRIVATE HPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Record shards written by node processes and merged by the launcher (issue #11).
hpp_add_gtest(record_shard_test SOURCES record_shard_test.cc LIBS hpp_record GTest::gmock)

# Run folder lock / reuse and zombie shared-memory cleanup (issue #12).
hpp_add_gtest(run_folder_test SOURCES run_folder_test.cc unplanned_faults_test.cc LIBS hpp_study GTest::gmock)

# The record files: gzip vs plain, per-topic decimation, the line reader (issue #14).
hpp_add_gtest(recorder_file_test SOURCES recorder_file_test.cc LIBS hpp_record ZLIB::ZLIB GTest::gmock)

# The live view's state and the shard tail that feeds it over DDS (issue #14).
hpp_add_gtest(live_state_test SOURCES live_state_test.cc LIBS hpp_live_view GTest::gmock)

# --rt-priority: SCHED_FIFO for the node processes (issue #11, real time on a busy machine).
hpp_add_gtest(rt_priority_test SOURCES rt_priority_test.cc LIBS hpp_host GTest::gmock)
# Split runs over hosts (issue #15): node selection, run id -> domain and partition.
hpp_add_gtest(node_selection_test SOURCES node_selection_test.cc LIBS hpp_split GTest::gmock)
