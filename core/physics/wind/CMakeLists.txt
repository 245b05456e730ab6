# Type 4 wind turbine sources: target_sources(hpp_core PRIVATE ...)
