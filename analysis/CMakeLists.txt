# Frequency-domain tools (hpp_frob_design; later hpp_analyze).
add_executable(hpp_frob_design hpp_frob_design.cc)
target_link_libraries(hpp_frob_design PRIVATE hpp_core CLI11::CLI11 hpp_warnings)
