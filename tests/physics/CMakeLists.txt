# Tests of core/physics: hpp_add_gtest(physics_test SOURCES ... LIBS hpp_core)
add_subdirectory(wind)
