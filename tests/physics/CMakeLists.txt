# Tests of core/physics (the wind turbine has its own folder).
hpp_add_gtest(physics_test
  SOURCES
    power_system_test.cc
    random_test.cc
    band_limited_noise_test.cc
    poc_meter_test.cc
    frequency_meter_test.cc
    pv_block_test.cc
    battery_test.cc
  LIBS hpp_core GTest::gmock)
add_subdirectory(wind)
