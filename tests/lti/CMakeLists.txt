# Tests of core/lti: hpp_add_gtest(lti_test SOURCES ... LIBS hpp_core)
