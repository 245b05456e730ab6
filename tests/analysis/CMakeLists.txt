hpp_add_gtest(analysis_test SOURCES loop_analysis_test.cc LIBS hpp_analysis GTest::gmock)
