# Tests of dds/ (and of the lockstep runtime across processes).
# toy_node: one node of the 3-node toy loop (bus/toy_loop.h) per process, for these tests and
# bench/bus_bench.
add_executable(toy_node toy_node_main.cc)
target_link_libraries(toy_node PRIVATE hpp_toy_loop hpp_dds CLI11::CLI11 spdlog::spdlog hpp_warnings)
add_executable(dds_peer dds_peer_main.cc)
target_link_libraries(dds_peer PRIVATE hpp_dds CLI11::CLI11 spdlog::spdlog hpp_warnings)

hpp_add_gtest(dds_test SOURCES dds_test.cc LIBS hpp_dds hpp_toy_loop GTest::gmock)
target_compile_definitions(dds_test PRIVATE HPP_TOY_NODE_PATH="$<TARGET_FILE:toy_node>"
                                            HPP_DDS_PEER_PATH="$<TARGET_FILE:dds_peer>")
add_dependencies(dds_test toy_node dds_peer)

hpp_add_gtest(dds_bus_suite_test SOURCES dds_bus_suite_test.cc LIBS hpp_dds GTest::gmock)

# Input checks of received samples over DDS (issue #7).
hpp_add_gtest(dds_validation_test SOURCES dds_validation_test.cc LIBS hpp_dds GTest::gmock)

# A participant from outside a run, with or without a DDS Security identity (issue #15).
add_executable(dds_outsider dds_outsider_main.cc)
target_link_libraries(dds_outsider PRIVATE hpp_dds hpp_host CLI11::CLI11 spdlog::spdlog hpp_warnings)

# The gettid cache that spares Fast DDS's assertion checks a system call (issue #11).
hpp_add_gtest(thread_id_cache_test SOURCES thread_id_cache_test.cc LIBS hpp_dds)

# The token a secured participant announces so that a peer may ask it to rebuild (issue #11).
hpp_add_gtest(repair_request_test SOURCES repair_request_test.cc LIBS hpp_dds)
