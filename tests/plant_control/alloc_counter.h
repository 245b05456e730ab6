#pragma once
// Count of global operator new calls in the plant_control test executable (the counting
// replacement of operator new/delete is defined in alloc_counter.cc).
#include <atomic>

namespace hpp::plant_control_alloc {
extern std::atomic<long> g_new_calls;
}
