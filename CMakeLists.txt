cmake_minimum_required(VERSION 3.20)
project(hpp_emulator VERSION 0.1.0 LANGUAGES CXX)

# Hybrid power plant frequency-control emulator (see README.md).

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(HPP_WERROR "Treat compiler warnings as errors" ON)

# Warnings for our own targets only (generated DDS code gets none, see idl/).
add_library(hpp_warnings INTERFACE)
target_compile_options(hpp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${HPP_WERROR}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)  # formatted text without fixed buffers (snprintf)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(GTest REQUIRED)
find_package(ZLIB REQUIRED)  # the gzip-compressed record (launch/record_file.h)
find_program(FASTDDSGEN fastddsgen REQUIRED)

enable_testing()
include(${PROJECT_SOURCE_DIR}/cmake/HppHelpers.cmake)

add_subdirectory(core)
add_subdirectory(idl)
add_subdirectory(bus)
add_subdirectory(dds)
add_subdirectory(analysis)
add_subdirectory(host)
add_subdirectory(asset_node)
add_subdirectory(plant_node)
add_subdirectory(hppc_node)
add_subdirectory(grid_node)
add_subdirectory(security)
add_subdirectory(launch)
add_subdirectory(bench)
add_subdirectory(tests)
