# Frequency-domain analysis (SPEC §7): the DDS-free library hpp_analysis (loop transfer
# functions, Algorithm 1, robust stability) and the hpp_analyze command (scenario -> CSV, JSON,
# plots via plot_analysis.py).
add_library(hpp_analysis STATIC loop_analysis.cc)
target_include_directories(hpp_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_analysis PUBLIC hpp_core PRIVATE hpp_warnings)

add_executable(hpp_frob_design hpp_frob_design.cc)
target_link_libraries(hpp_frob_design PRIVATE hpp_core CLI11::CLI11 hpp_warnings)
