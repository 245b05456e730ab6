# The launcher (hpp_launch, which also merges the record shards), the in-process runner, and the
# scenario files of the product (*.yaml in this folder and in studies/).
include(${CMAKE_CURRENT_SOURCE_DIR}/supervisor.cmake)

add_library(hpp_record STATIC node_stats.cc record_file.cc recorder.cc run_summary.cc)
target_include_directories(hpp_record PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_record PUBLIC hpp_host nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB hpp_warnings)

add_library(hpp_inprocess STATIC inprocess_run.cc)
target_link_libraries(hpp_inprocess PUBLIC hpp_record hpp_asset_node hpp_plant_node hpp_hppc_node hpp_grid_node
                      PRIVATE hpp_warnings)

add_library(hpp_study STATIC run_folder.cc study.cc study_runner.cc unplanned_faults.cc)
target_link_libraries(hpp_study PUBLIC hpp_record hpp_supervisor PRIVATE hpp_warnings)
target_compile_definitions(hpp_study PRIVATE HPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(hpp_launch launch_main.cc)
target_link_libraries(hpp_launch PRIVATE hpp_inprocess hpp_study hpp_supervisor hpp_dds hpp_security CLI11::CLI11
                      hpp_warnings)
target_compile_definitions(hpp_launch PRIVATE HPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
