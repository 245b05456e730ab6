target_sources(hpp_core PRIVATE sim_time.cc)
