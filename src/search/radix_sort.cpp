#include "facet/search/radix_sort.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <utility>

namespace facet::search {

void StableSortByKey(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values) {
  if (keys.size() != values.size()) throw std::invalid_argument("StableSortByKey: keys and values differ in size");
  std::uint64_t max_key = 0;
  for (std::uint64_t k : keys) max_key = std::max(max_key, k);
  constexpr int kBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  std::vector<std::uint64_t> keys2(keys.size());
  std::vector<std::uint32_t> values2(values.size());
  std::vector<std::size_t> count(kBuckets);
  for (int shift = 0; shift < static_cast<int>(std::bit_width(max_key)); shift += kBits) {
    std::fill(count.begin(), count.end(), 0);
    for (std::uint64_t k : keys) ++count[(k >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (auto& c : count) sum += std::exchange(c, sum);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::size_t at = count[(keys[i] >> shift) & (kBuckets - 1)]++;
      keys2[at] = keys[i];
      values2[at] = values[i];
    }
    keys.swap(keys2);
    values.swap(values2);
  }
}

}  // namespace facet::search
