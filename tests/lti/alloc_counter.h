#pragma once
// Count of global operator new calls in the lti test executable (defined, together with the
// replacement operator new, in discrete_system_test.cc).
#include <atomic>

namespace hpp::testing_alloc {
extern std::atomic<long> g_new_calls;
}
