# Frequency-domain analysis (SPEC §7): the DDS-free library hpp_analysis (loop transfer
# functions, Algorithm 1, robust stability) and the hpp_analyze command (scenario -> CSV, JSON,
# plots via plot_analysis.py). hpp_analyze replaces the older hpp_frob_design demo.
add_library(hpp_analysis STATIC loop_analysis.cc discrete_loop.cc)
target_include_directories(hpp_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_analysis PUBLIC hpp_core PRIVATE hpp_warnings)

add_executable(hpp_analyze hpp_analyze.cc)
target_link_libraries(hpp_analyze PRIVATE hpp_analysis hpp_host hpp_supervisor fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json hpp_warnings)
target_compile_definitions(hpp_analyze PRIVATE HPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
