#include "tests/plant_control/alloc_counter.h"

#include <cstdlib>
#include <new>

namespace hpp::plant_control_alloc {
std::atomic<long> g_new_calls{0};
}

// Counting replacements of the global allocation functions (whole test executable).
void* operator new(std::size_t n) {
  hpp::plant_control_alloc::g_new_calls.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
