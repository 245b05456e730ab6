# Hosting of nodes: topology, node base class, the common main of node executables (over DDS).
add_library(hpp_host STATIC topology.cc record_shard.cc rt_priority.cc)
target_include_directories(hpp_host PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_host PUBLIC hpp_scenario hpp_bus hpp_msgs PRIVATE spdlog::spdlog hpp_warnings)

add_library(hpp_node_main STATIC node_host.cc)
target_link_libraries(hpp_node_main PUBLIC hpp_host hpp_dds CLI11::CLI11 spdlog::spdlog PRIVATE hpp_warnings)
