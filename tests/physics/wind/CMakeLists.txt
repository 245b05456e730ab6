# Type 4 wind turbine tests (core/physics/wind).
hpp_add_gtest(wind_test
  SOURCES
    aerodynamics_test.cc
    drive_train_test.cc
    pitch_control_test.cc
    wt_converter_test.cc
    wind_turbine_test.cc
  LIBS hpp_core)
