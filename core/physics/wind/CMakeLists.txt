# Type 4 wind turbine: aerodynamics, drive train, pitch control, converter chain, assembly.
target_sources(hpp_core PRIVATE
  aerodynamics.cc
  drive_train.cc
  pitch_control.cc
  wt_converter.cc
  wind_turbine.cc)
