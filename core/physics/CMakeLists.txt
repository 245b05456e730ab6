# Sources of core/physics are added here with target_sources(hpp_core PRIVATE ...).
add_subdirectory(wind)
