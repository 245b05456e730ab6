# Tests of core/control.
hpp_add_gtest(control_test
  SOURCES
    first_order_lag_test.cc
    rate_limiter_test.cc
    saturation_test.cc
    pi_controller_test.cc
    fcr_droop_test.cc
    ffr_trapezoid_test.cc
    asset_fc_test.cc
    asset_controller_test.cc
  LIBS hpp_core GTest::gmock)
