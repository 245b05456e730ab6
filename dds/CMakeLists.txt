# The one Fast DDS layer (SPEC R-P1, R-D1, R-D4): RAII participant, typed endpoints, DdsBus,
# QoS profile file and domain id. Only this folder includes Fast DDS headers.
add_library(hpp_dds STATIC dds_bus.cc domain_id.cc repair_request.cc thread_id_cache.cc)
target_include_directories(hpp_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_dds PUBLIC hpp_bus PRIVATE hpp_msgs_dds fastrtps fastcdr spdlog::spdlog hpp_warnings)
target_compile_definitions(hpp_dds PRIVATE
  HPP_QOS_PROFILES_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/qos_profiles.xml")

# Ship the QoS profiles next to the binaries (found by FindQosProfilesFile).
configure_file(qos_profiles.xml ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hpp_qos_profiles.xml COPYONLY)
install(FILES qos_profiles.xml DESTINATION share/hpp RENAME hpp_qos_profiles.xml)
