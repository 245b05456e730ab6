# DDS-free bus layer (SPEC R-P2, R-T1..R-T5): bus interface, in-process bus, link models,
# lockstep gate and scheduler, lifecycle handshake, real-time pacing. Uses the generated message
# types (hpp_msgs: fastcdr only), never Fast DDS.
add_library(hpp_bus STATIC
  bus.cc
  in_process_bus.cc
  lifecycle.cc
  link_model.cc
  lockstep_gate.cc
  lockstep_runner.cc
  node_schedule.cc
  periodic_loop.cc
  reader.cc)
target_include_directories(hpp_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_bus PUBLIC hpp_core hpp_msgs spdlog::spdlog PRIVATE hpp_warnings)
