# DDS-free bus layer (SPEC R-P2, R-T1..R-T5): bus interface, in-process bus, link models,
# lockstep gate and scheduler, lifecycle handshake, real-time pacing. Uses the generated message
# types (hpp_msgs: fastcdr only), never Fast DDS.
add_library(hpp_bus STATIC
  bus.cc
  bus_stats.cc
  discovery_repair.cc
  in_process_bus.cc
  latency_histogram.cc
  lifecycle.cc
  lockstep_gate.cc
  lockstep_runner.cc
  node_schedule.cc
  periodic_loop.cc
  reader.cc
  sample_validation.cc)
target_include_directories(hpp_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_bus PUBLIC hpp_stop_signal hpp_core hpp_msgs spdlog::spdlog nlohmann_json::nlohmann_json PRIVATE hpp_warnings)

# The stop-by-signal flag (bus/stop_signal.h): shared by the node hosts, the loops and the launcher.
add_library(hpp_stop_signal STATIC stop_signal.cc)
target_include_directories(hpp_stop_signal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hpp_stop_signal PRIVATE hpp_warnings)

# A 3-node toy control loop over the bus (bus/toy_loop.h): the tests of the lockstep runtime
# across processes and bench/bus_bench run it.
add_library(hpp_toy_loop STATIC toy_loop.cc)
target_link_libraries(hpp_toy_loop PUBLIC hpp_bus PRIVATE hpp_warnings)
