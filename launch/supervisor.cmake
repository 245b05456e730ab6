# Process supervisor and progress display of the launcher (hpp_launch). Included from
# launch/CMakeLists.txt; paths are relative to this file so it works from any includer.
add_library(hpp_supervisor STATIC
  ${CMAKE_CURRENT_LIST_DIR}/process_supervisor.cc
  ${CMAKE_CURRENT_LIST_DIR}/progress.cc
  ${CMAKE_CURRENT_LIST_DIR}/shm_cleanup.cc)
target_include_directories(hpp_supervisor PUBLIC ${CMAKE_CURRENT_LIST_DIR}/..)
target_link_libraries(hpp_supervisor PUBLIC hpp_stop_signal spdlog::spdlog PRIVATE hpp_warnings)
