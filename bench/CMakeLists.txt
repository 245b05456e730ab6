# Benchmarks (SPEC section 10: measured by a command, never by a timed unit test).
# bus_bench: lockstep ticks/s of the 3-node toy loop (in-process vs 3 processes over DDS) and
# real-time one-way latency over shared memory. Needs the toy_node helper from tests/dds.
add_executable(bus_bench bus_bench.cc)
target_link_libraries(bus_bench PRIVATE hpp_toy_loop hpp_dds hpp_supervisor CLI11::CLI11 spdlog::spdlog hpp_warnings)
target_compile_definitions(bus_bench PRIVATE HPP_TOY_NODE_PATH="$<TARGET_FILE:toy_node>")
add_dependencies(bus_bench toy_node)
