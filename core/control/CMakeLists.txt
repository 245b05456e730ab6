# Sources of core/control (time-domain control blocks and asset frequency controllers).
target_sources(hpp_core PRIVATE
  first_order_lag.cc
  rate_limiter.cc
  saturation.cc
  pi_controller.cc
  fcr_droop.cc
  ffr_trapezoid.cc
  asset_fc.cc
  asset_controller.cc
)
