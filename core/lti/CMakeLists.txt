# Sources of core/lti are added here with target_sources(hpp_core PRIVATE ...).
