# DDS Security (issue #15): the grants of the permissions documents.
hpp_add_gtest(access_rules_test SOURCES access_rules_test.cc LIBS hpp_security GTest::gmock)
target_compile_definitions(access_rules_test PRIVATE HPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A peer's rebuild request (SIGUSR1) to a secured participant (dds/dds_bus.cc).
hpp_add_gtest(rebuild_request_test SOURCES rebuild_request_test.cc LIBS hpp_security hpp_dds GTest::gmock)
