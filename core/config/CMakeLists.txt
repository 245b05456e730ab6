target_sources(hpp_core PRIVATE config_node.cc)
