# End-to-end tests of hpp_launch (separate processes over DDS and in process), label "e2e".
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(case inprocess_physics strategies multiprocess_identical bad_input stress record_formats plant_inputs
             benchmark_operating_point large_plant)
  add_test(NAME e2e.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_test.py --bin ${CMAKE_BINARY_DIR}/bin
                   --launch ${PROJECT_SOURCE_DIR}/launch --work ${CMAKE_CURRENT_BINARY_DIR}/work --case ${case})
  set_tests_properties(e2e.${case} PROPERTIES LABELS e2e TIMEOUT 900)
endforeach()
# The multi-process cases each start 13 processes; running them side by side on 2 cores only
# slows both down.
set_tests_properties(e2e.multiprocess_identical e2e.stress PROPERTIES RUN_SERIAL TRUE)
# The 120-asset plant over DDS: 126 processes, 2-4 min on 2 cores (README "Performance").
set_tests_properties(e2e.large_plant PROPERTIES RUN_SERIAL TRUE TIMEOUT 1800 LABELS "e2e;long")
# The paper's studies on the small plant, in process (issue #6).
foreach(case delay_comparison robust_params robust_delay robust_malfunction delay_margin sweep_cli bad_study)
  add_test(NAME e2e.study_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/study_test.py --bin ${CMAKE_BINARY_DIR}/bin
                   --launch ${PROJECT_SOURCE_DIR}/launch --work ${CMAKE_CURRENT_BINARY_DIR}/work --case ${case})
  set_tests_properties(e2e.study_${case} PROPERTIES LABELS e2e TIMEOUT 1200)
endforeach()
# Fault injection (issue #7): kills and restarts over DDS, link faults, determinism with faults.
foreach(case kill_ess kill_hppc outage loss determinism realtime_restart)
  add_test(NAME e2e.fault_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.py --bin ${CMAKE_BINARY_DIR}/bin
                   --launch ${PROJECT_SOURCE_DIR}/launch --work ${CMAKE_CURRENT_BINARY_DIR}/work --case ${case})
  set_tests_properties(e2e.fault_${case} PROPERTIES LABELS e2e TIMEOUT 900)
endforeach()
set_tests_properties(e2e.fault_kill_ess e2e.fault_kill_hppc e2e.fault_determinism e2e.fault_realtime_restart
                     PROPERTIES RUN_SERIAL TRUE)
# Long runs, left out of the default `ctest -LE long` (scripts/run_tests.sh; --all runs them):
# fault determinism and the HPPC kill (~25-45 s each, serial) and three paper studies. The default
# keeps multiprocess_identical, stress, the unplanned faults and fault_kill_ess/outage/loss.
set_tests_properties(e2e.fault_determinism e2e.fault_kill_hppc e2e.study_delay_comparison e2e.study_robust_delay
                     e2e.study_robust_malfunction PROPERTIES LABELS "e2e;long")
# Faults nobody scripted (issue #12): crashes and freezes in lockstep and real time, Ctrl-C,
# SIGTERM, a run folder in use, real time at 10x.
foreach(case lockstep_crash lockstep_restart lockstep_freeze realtime_crash realtime_restart realtime_freeze
             sigint_launcher sigterm_inprocess folder_in_use realtime_fast)
  add_test(NAME e2e.unplanned_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/unplanned_test.py --bin ${CMAKE_BINARY_DIR}/bin
                   --launch ${PROJECT_SOURCE_DIR}/launch --work ${CMAKE_CURRENT_BINARY_DIR}/work --case ${case})
  set_tests_properties(e2e.unplanned_${case} PROPERTIES LABELS e2e TIMEOUT 900)
endforeach()
# Every case with DDS processes runs alone: next to another 13-process run on 2 cores, start-up
# and acknowledgment waits were seen to run out (load average 14), which is not what they test.
set_tests_properties(e2e.unplanned_lockstep_crash e2e.unplanned_lockstep_restart e2e.unplanned_lockstep_freeze
                     e2e.unplanned_realtime_crash e2e.unplanned_realtime_restart e2e.unplanned_realtime_freeze
                     e2e.unplanned_realtime_fast
                     e2e.unplanned_sigint_launcher PROPERTIES RUN_SERIAL TRUE)
# The live view in headless chromium (issue #14): live in process and over DDS, and hpp_view's
# replay. Label "browser" (each well under a minute); exit 77 (skipped) without chromium.
foreach(case inprocess multiprocess realtime replay)
  add_test(NAME view.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/view_test.py --bin ${CMAKE_BINARY_DIR}/bin
                   --launch ${PROJECT_SOURCE_DIR}/launch --work ${CMAKE_CURRENT_BINARY_DIR}/work --case ${case})
  set_tests_properties(view.${case} PROPERTIES LABELS "browser" TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
set_tests_properties(view.multiprocess view.realtime PROPERTIES RUN_SERIAL TRUE)
# DDS Security (issue #15): keystore, outside participants against a secured run, and the
# secured lockstep record against the plain one.
foreach(case keystore outsider foreign identical)
  add_test(NAME e2e.security_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/security_test.py --bin ${CMAKE_BINARY_DIR}/bin
                   --launch ${PROJECT_SOURCE_DIR}/launch --work ${CMAKE_CURRENT_BINARY_DIR}/work --case ${case})
  set_tests_properties(e2e.security_${case} PROPERTIES LABELS e2e TIMEOUT 900)
endforeach()
set_tests_properties(e2e.security_outsider e2e.security_foreign e2e.security_identical PROPERTIES RUN_SERIAL TRUE)
# A run split over hosts (issue #15): refused combinations, --transport udp/shm, and two network
# namespaces joined by a veth pair (UDP only; lockstep record = in process, a restart on the
# host without the grid, real time with a discovery server given by address). The namespace
# cases need root and exit 77 (skipped) with a message where namespaces cannot be made.
foreach(case bad_input transport netns_lockstep netns_restart netns_realtime)
  add_test(NAME e2e.split_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/split_test.py --bin ${CMAKE_BINARY_DIR}/bin
                   --launch ${PROJECT_SOURCE_DIR}/launch --work ${CMAKE_CURRENT_BINARY_DIR}/work --case ${case})
  set_tests_properties(e2e.split_${case} PROPERTIES LABELS e2e TIMEOUT 900 SKIP_RETURN_CODE 77)
endforeach()
set_tests_properties(e2e.split_transport e2e.split_netns_lockstep e2e.split_netns_restart e2e.split_netns_realtime
                     PROPERTIES RUN_SERIAL TRUE)
