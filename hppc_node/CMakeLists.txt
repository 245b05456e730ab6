add_library(hpp_hppc_node STATIC hppc_node.cc)
target_include_directories(hpp_hppc_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_hppc_node PUBLIC hpp_host PRIVATE hpp_warnings)

add_executable(hppc_node main.cc)
target_link_libraries(hppc_node PRIVATE hpp_hppc_node hpp_node_main hpp_warnings)
