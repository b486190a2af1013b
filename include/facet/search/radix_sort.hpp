#pragma once
/// \file A stable LSD radix sort of (key, value) pairs by key: O(n) per 11 key bits, for the
/// all-points passes (voxel keys, seed scores) where std::sort's n log n shows.
#include <cstdint>
#include <vector>

namespace facet::search {

/// Sorts `values` along with `keys` (same size), ascending by key; equal keys keep their order.
/// A pass is made only for the 11-bit digits in which the keys differ.
void StableSortByKey(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values);

}  // namespace facet::search
