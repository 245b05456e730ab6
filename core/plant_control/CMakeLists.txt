target_sources(hpp_core PRIVATE reserve_dispatch.cc nominal_models.cc plant_controller.cc
  proportional_dispatch.cc model_based_estimator.cc hpp_controller.cc)
