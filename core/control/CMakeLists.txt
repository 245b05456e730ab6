# Sources of core/control are added here with target_sources(hpp_core PRIVATE ...).
