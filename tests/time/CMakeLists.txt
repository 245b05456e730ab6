hpp_add_gtest(time_test SOURCES sim_time_test.cc LIBS hpp_core)
