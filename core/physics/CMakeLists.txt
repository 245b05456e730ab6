# Sources of core/physics: grid model, PoC/frequency meters, PV block, battery, seeded RNG.
target_sources(hpp_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/random.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/power_system.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/band_limited_noise.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/poc_meter.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/frequency_meter.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/pv_block.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/battery.cc
)
# Bit-for-bit reproducible random streams: no fused multiply-add contraction (see random.h).
set_source_files_properties(
  ${CMAKE_CURRENT_SOURCE_DIR}/random.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/band_limited_noise.cc
  TARGET_DIRECTORY hpp_core
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
add_subdirectory(wind)
