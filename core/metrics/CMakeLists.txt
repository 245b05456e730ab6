target_sources(hpp_core PRIVATE event_metrics.cc nordic_compliance.cc stability.cc)
