# Type 4 wind turbine tests: hpp_add_gtest(wind_test SOURCES ... LIBS hpp_core)
