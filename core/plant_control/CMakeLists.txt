target_sources(hpp_core PRIVATE reserve_dispatch.cc)
