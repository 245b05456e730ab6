# Message types (SPEC section 4), generated at build time by fastddsgen into the build tree.
# Node code includes them as "idl/hpp_msgs.h" (types in namespace hpp::msg) and links hpp_msgs.
# The generated code needs only fastcdr; DDS type support (XPubSubTypes) is compiled into the
# separate hpp_msgs_dds target, which only dds/ links.
set(HPP_IDL_FILES hpp_msgs)
set(HPP_IDL_OUT ${CMAKE_BINARY_DIR}/gen/idl)
set(_types_src)
set(_pubsub_src)
foreach(name IN LISTS HPP_IDL_FILES)
  set(_outs ${HPP_IDL_OUT}/${name}.h ${HPP_IDL_OUT}/${name}.cxx
            ${HPP_IDL_OUT}/${name}PubSubTypes.h ${HPP_IDL_OUT}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${_outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${HPP_IDL_OUT}
    COMMAND ${FASTDDSGEN} -replace -d ${HPP_IDL_OUT} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND _types_src ${HPP_IDL_OUT}/${name}.cxx)
  list(APPEND _pubsub_src ${HPP_IDL_OUT}/${name}PubSubTypes.cxx)
endforeach()

# Generated code: compiled without our warning flags (no hpp_warnings).
add_library(hpp_msgs STATIC ${_types_src})
target_include_directories(hpp_msgs SYSTEM PUBLIC ${CMAKE_BINARY_DIR}/gen)
target_link_libraries(hpp_msgs PUBLIC fastcdr)
set_target_properties(hpp_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(hpp_msgs_dds STATIC ${_pubsub_src})
target_link_libraries(hpp_msgs_dds PUBLIC hpp_msgs fastrtps)
set_target_properties(hpp_msgs_dds PROPERTIES POSITION_INDEPENDENT_CODE ON)
