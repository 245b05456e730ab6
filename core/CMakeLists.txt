# hpp_core: the DDS-free math of the emulator (time, LTI systems, control blocks, physics).
# Each subfolder appends its sources with target_sources(); no GLOB.
add_library(hpp_core STATIC)
target_include_directories(hpp_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_core PUBLIC Eigen3::Eigen yaml-cpp PRIVATE fmt::fmt hpp_warnings)

add_subdirectory(time)
add_subdirectory(config)
add_subdirectory(metrics)
add_subdirectory(lti)
add_subdirectory(link)
add_subdirectory(control)
add_subdirectory(physics)
add_subdirectory(plant_control)
add_subdirectory(scenario)
