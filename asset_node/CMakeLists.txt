add_library(hpp_asset_node STATIC asset_device.cc asset_node.cc)
target_include_directories(hpp_asset_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_asset_node PUBLIC hpp_host PRIVATE hpp_warnings)

add_executable(asset_node main.cc)
target_link_libraries(asset_node PRIVATE hpp_asset_node hpp_node_main hpp_warnings)
