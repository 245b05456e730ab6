# DDS Security keystore of a scenario (issue #15): access rules from the topology, keys,
# certificates and signed documents through the openssl command (Debian package openssl).
add_library(hpp_security STATIC access_rules.cc keystore.cc)
target_include_directories(hpp_security PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_security PUBLIC hpp_host PRIVATE hpp_warnings)

add_executable(hpp_security_tool hpp_security_main.cc)
set_target_properties(hpp_security_tool PROPERTIES OUTPUT_NAME hpp_security)
target_link_libraries(hpp_security_tool PRIVATE hpp_security CLI11::CLI11 hpp_warnings)
