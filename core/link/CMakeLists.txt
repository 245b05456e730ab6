target_sources(hpp_core PRIVATE link_model.cc)
