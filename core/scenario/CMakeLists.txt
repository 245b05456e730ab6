# Scenario files (YAML) -> validated Scenario struct. A library of its own because it also
# knows the bus's link models (hpp_bus), which build on hpp_core.
add_library(hpp_scenario STATIC scenario.cc operating_point.cc)
target_include_directories(hpp_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_scenario PUBLIC hpp_core hpp_bus PRIVATE hpp_warnings)
