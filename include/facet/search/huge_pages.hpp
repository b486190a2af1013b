#pragma once
/// \file Transparent huge pages for the large per-point buffers of the all-points passes (voxel
/// grid, neighbour table, radix sort, seed order).
#include <cstddef>
#include <vector>

namespace facet::search {

/// Advises the kernel to back the whole 2 MiB pages within [data, data + bytes) with transparent
/// huge pages (Linux, THP in "madvise" mode; advice only, a no-op elsewhere or for smaller
/// ranges). Call it before the first write: this VM's page faults are costly (paravirtual MMU),
/// and a 16 MiB buffer takes 8 faults of 2 MiB instead of 4 096 of 4 KiB.
void AdviseHugePages(const void* data, std::size_t bytes);

/// `v` (empty) with room for n elements, that storage advised onto huge pages before anything is
/// written to it (see AdviseHugePages); fill it with push_back.
template <class T>
void ReserveOnHugePages(std::vector<T>& v, std::size_t n) {
  v.clear();
  v.reserve(n);
  AdviseHugePages(v.data(), n * sizeof(T));
}

/// `v` (empty) resized to n copies of `value`, its storage advised onto huge pages before it is
/// written (see AdviseHugePages).
template <class T>
void AssignOnHugePages(std::vector<T>& v, std::size_t n, const T& value) {
  ReserveOnHugePages(v, n);
  v.assign(n, value);
}

}  // namespace facet::search
