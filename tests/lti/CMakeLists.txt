# Tests of core/lti. One executable: discrete_system_test.cc replaces the global operator new
# with a counting one (see alloc_counter.h) used by the no-allocation tests.
hpp_add_gtest(lti_test
  SOURCES
    polynomial_test.cc
    transfer_function_test.cc
    balance_test.cc
    discretize_test.cc
    discrete_system_test.cc
    frob_filter_test.cc
    frob_test.cc
    pi_tuning_test.cc
  LIBS hpp_core)
