#pragma once
/// \file A stable LSD radix sort of (key, value) pairs by key: O(n) per 11 key bits, for the
/// all-points passes (voxel keys, seed scores) where std::sort's n log n shows.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace facet::search {

/// Advises the kernel to back the whole 2 MiB pages within [data, data + bytes) with transparent
/// huge pages (Linux, THP in "madvise" mode; advice only, a no-op elsewhere or for smaller
/// ranges). Call it before the first write: this VM's page faults are costly (paravirtual MMU),
/// and a 16 MiB buffer takes 8 faults of 2 MiB instead of 4 096 of 4 KiB.
void AdviseHugePages(const void* data, std::size_t bytes);

/// `v` (empty) resized to n copies of `value`, its storage advised onto huge pages before it is
/// written (see AdviseHugePages).
template <class T>
void AssignOnHugePages(std::vector<T>& v, std::size_t n, const T& value) {
  v.clear();
  v.reserve(n);
  AdviseHugePages(v.data(), n * sizeof(T));
  v.assign(n, value);
}

/// Sorts `values` along with `keys` (same size), ascending by key; equal keys keep their order.
/// A pass is made only for the 11-bit digits in which the keys differ.
void StableSortByKey(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values);

}  // namespace facet::search
