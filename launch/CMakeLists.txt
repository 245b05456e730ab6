# The launcher (hpp_launch, which also merges the record shards), the in-process runner, and the
# scenario files of the product (*.yaml in this folder and in studies/).
include(${CMAKE_CURRENT_SOURCE_DIR}/supervisor.cmake)

add_library(hpp_record STATIC node_stats.cc record_file.cc recorder.cc record_merge.cc run_summary.cc two_workers.cc)
target_include_directories(hpp_record PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_record PUBLIC hpp_host nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB hpp_warnings)

add_library(hpp_inprocess STATIC inprocess_run.cc)
target_link_libraries(hpp_inprocess PUBLIC hpp_record hpp_asset_node hpp_plant_node hpp_hppc_node hpp_grid_node
                      PRIVATE hpp_warnings)

add_library(hpp_study STATIC run_folder.cc study.cc study_runner.cc unplanned_faults.cc)
target_link_libraries(hpp_study PUBLIC hpp_record hpp_supervisor PRIVATE hpp_warnings)
target_compile_definitions(hpp_study PRIVATE HPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Split runs over hosts (issue #15): node selection, run id, and hpp_merge for the record.
add_library(hpp_split STATIC node_selection.cc)
target_include_directories(hpp_split PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_split PUBLIC hpp_host PRIVATE hpp_warnings)
add_executable(hpp_merge merge_main.cc)
target_link_libraries(hpp_merge PRIVATE hpp_split hpp_study CLI11::CLI11 spdlog::spdlog hpp_warnings)

add_executable(hpp_launch launch_main.cc multiprocess_run.cc)
target_link_libraries(hpp_launch PRIVATE hpp_inprocess hpp_study hpp_supervisor hpp_dds hpp_security hpp_split
                      CLI11::CLI11 hpp_warnings)

# The live view (issue #14): hpp_launch --view and hpp_view serve launch/view_page/ (embedded at
# build time, launch/embed_view_page.cmake) and a Server-Sent Events stream with cpp-httplib.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(_view_page ${CMAKE_CURRENT_SOURCE_DIR}/view_page/index.html ${CMAKE_CURRENT_SOURCE_DIR}/view_page/app.js
               ${CMAKE_CURRENT_SOURCE_DIR}/view_page/style.css)
string(REPLACE ";" "|" _view_page_arg "${_view_page}")
set(_view_cc ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cc)
add_custom_command(OUTPUT ${_view_cc}
                   COMMAND ${CMAKE_COMMAND} -DOUT=${_view_cc} -DFILES=${_view_page_arg}
                           -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_view_page.cmake
                   DEPENDS ${_view_page} ${CMAKE_CURRENT_SOURCE_DIR}/embed_view_page.cmake
                   COMMENT "Embedding the live view page" VERBATIM)
add_library(hpp_live_view STATIC live_state.cc live_view.cc view_replay.cc ${_view_cc})
target_include_directories(hpp_live_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_live_view PUBLIC hpp_record PRIVATE PkgConfig::HTTPLIB spdlog::spdlog hpp_warnings)
target_link_libraries(hpp_launch PRIVATE hpp_live_view)

add_executable(hpp_view view_main.cc)
target_link_libraries(hpp_view PRIVATE hpp_live_view hpp_scenario hpp_stop_signal CLI11::CLI11 spdlog::spdlog hpp_warnings)
