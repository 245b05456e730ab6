hpp_add_gtest(plant_control_test SOURCES reserve_dispatch_test.cc nominal_models_test.cc
  plant_controller_test.cc proportional_dispatch_test.cc model_based_estimator_test.cc
  hpp_controller_test.cc alloc_counter.cc
  LIBS hpp_core GTest::gmock)
