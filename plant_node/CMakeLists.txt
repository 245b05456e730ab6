add_library(hpp_plant_node STATIC plant_node.cc)
target_include_directories(hpp_plant_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_plant_node PUBLIC hpp_host PRIVATE hpp_warnings)

add_executable(plant_node main.cc)
target_link_libraries(plant_node PRIVATE hpp_plant_node hpp_node_main hpp_warnings)
