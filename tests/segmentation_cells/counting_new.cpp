// Replaces the global operator new/delete of this executable (malloc/free plus a counter). Its
// own translation unit, kept out of unity batches: GCC would otherwise inline the replaced delete
// (free) next to new-expressions and warn (-Wmismatched-new-delete).
#include "counting_new.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace facet::testing {
std::size_t AllocationCount() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace facet::testing
