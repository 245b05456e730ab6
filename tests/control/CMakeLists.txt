# Tests of core/control: hpp_add_gtest(control_test SOURCES ... LIBS hpp_core)
