# Sources of core/lti: polynomials, transfer functions, discretisation, discrete runtime,
# FROB filter and observer, PI tuning.
target_sources(hpp_core PRIVATE
  polynomial.cc
  transfer_function.cc
  balance.cc
  discretize.cc
  discrete_system.cc
  frob_filter.cc
  frob.cc
  pi_tuning.cc)
