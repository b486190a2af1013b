#pragma once
// The global operator new of this test executable counts its calls (counting_new.cpp).
#include <cstddef>

namespace facet::testing {
/// Calls of the global operator new so far in this process.
std::size_t AllocationCount();
}  // namespace facet::testing
