#include "facet/search/radix_sort.hpp"

#include <stdexcept>
#include <utility>

namespace facet::search {

void StableSortByKey(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values) {
  if (keys.size() != values.size()) throw std::invalid_argument("StableSortByKey: keys and values differ in size");
  if (keys.empty()) return;
  constexpr int kBits = 11;
  constexpr int kDigits = (64 + kBits - 1) / kBits;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  auto digit = [](std::uint64_t k, int d) { return static_cast<std::size_t>((k >> (d * kBits)) & (kBuckets - 1)); };
  // Every digit's histogram in one pass; a digit that all keys share costs no pass.
  std::vector<std::size_t> count(kDigits * kBuckets, 0);
  for (std::uint64_t k : keys)
    for (int d = 0; d < kDigits; ++d) ++count[d * kBuckets + digit(k, d)];
  std::vector<std::uint64_t> keys2(keys.size());
  std::vector<std::uint32_t> values2(values.size());
  for (int d = 0; d < kDigits; ++d) {
    std::size_t* next = count.data() + d * kBuckets;
    if (next[digit(keys[0], d)] == keys.size()) continue;
    std::size_t sum = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) sum += std::exchange(next[b], sum);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::size_t at = next[digit(keys[i], d)]++;
      keys2[at] = keys[i];
      values2[at] = values[i];
    }
    keys.swap(keys2);
    values.swap(values2);
  }
}

}  // namespace facet::search
