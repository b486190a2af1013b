// Batcher's odd-even merge sorting networks for up to 8 or 16 keys: compare-exchanges without
// branches, for the short sorted lists of nearest-neighbour searches (where an insertion sort
// mispredicts about once per key).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>

namespace facet::search {

/// The comparators of Batcher's odd-even merge sort of N (a power of two) inputs: 19 for 8, 63
/// for 16 (K. E. Batcher, "Sorting networks and their applications", AFIPS SJCC 1968).
template <std::size_t N, std::size_t C>
constexpr std::array<std::pair<std::uint8_t, std::uint8_t>, C> BatcherPairs() {
  std::array<std::pair<std::uint8_t, std::uint8_t>, C> out{};
  std::size_t c = 0;
  for (std::size_t p = 1; p < N; p *= 2)
    for (std::size_t k = p; k >= 1; k /= 2)
      for (std::size_t j = k % p; j + k < N; j += 2 * k)
        for (std::size_t i = 0; i < k && i + j + k < N; ++i)
          if ((i + j) / (2 * p) == (i + j + k) / (2 * p)) {
            if (c < C) out[c] = {static_cast<std::uint8_t>(i + j), static_cast<std::uint8_t>(i + j + k)};
            ++c;
          }
  if (c != C) throw std::logic_error("BatcherPairs: comparator count");  // at compile time: not constant
  return out;
}
template <std::size_t N>
constexpr auto kBatcher = BatcherPairs<N, N == 8 ? 19 : 63>();

/// Sorts keys[0, n), n <= N (8 or 16), ascending with a sorting network on N slots (the rest
/// filled with the largest key, in a local copy): compare-exchanges without branches,
/// where the insertion sort of ~14 survivors mispredicted about once per key. Keys are distinct
/// (the index is in their low bits), so the order is the same as any sort's.
template <std::size_t N>
void SortNetwork(std::uint64_t* keys, std::size_t n) {
  std::array<std::uint64_t, N> v;
  v.fill(~std::uint64_t{0});
  std::copy_n(keys, n, v.begin());
  constexpr const auto& pairs = kBatcher<N>;
#pragma GCC unroll 64
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    const std::uint64_t a = v[pairs[c].first], b = v[pairs[c].second];
    v[pairs[c].first] = a < b ? a : b;
    v[pairs[c].second] = a < b ? b : a;
  }
  std::copy_n(v.begin(), n, keys);
}

}  // namespace facet::search
