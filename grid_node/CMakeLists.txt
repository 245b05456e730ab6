add_library(hpp_grid_node STATIC grid_node.cc)
target_include_directories(hpp_grid_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_grid_node PUBLIC hpp_host PRIVATE hpp_warnings)

add_executable(grid_node main.cc)
target_link_libraries(grid_node PRIVATE hpp_grid_node hpp_node_main hpp_warnings)
