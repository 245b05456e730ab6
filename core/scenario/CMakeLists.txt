# Scenario files (YAML) -> validated Scenario struct, its process-fault schedule
# (fault_schedule.h) and the controller parameters it gives (controller_config.h).
# DDS-free and bus-free: the link models it reads live in core/link (the bus applies them).
add_library(hpp_scenario STATIC scenario.cc operating_point.cc fault_schedule.cc controller_config.cc)
target_include_directories(hpp_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_scenario PUBLIC hpp_core PRIVATE fmt::fmt hpp_warnings)
