hpp_add_gtest(metrics_test SOURCES event_metrics_test.cc nordic_compliance_test.cc stability_test.cc
  LIBS hpp_core GTest::gmock)
