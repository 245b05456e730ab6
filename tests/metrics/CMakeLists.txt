hpp_add_gtest(metrics_test SOURCES event_metrics_test.cc LIBS hpp_core)
