#include "facet/search/radix_sort.hpp"

#include "facet/search/huge_pages.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <utility>

namespace facet::search {

namespace {

/// The LSD passes over `passes` digits of `width` bits (passes known at compile time, so the
/// histogram loop is unrolled as it was for the fixed six digits).
template <int kPasses>
void RadixPasses(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values, int width) {
  const std::size_t buckets = std::size_t{1} << width;
  const std::uint64_t mask = buckets - 1;
  auto digit = [&](std::uint64_t k, int d) { return static_cast<std::size_t>((k >> (d * width)) & mask); };
  // Every digit's histogram in one pass; a digit that all keys share costs no pass.
  std::vector<std::size_t> count(static_cast<std::size_t>(kPasses) * buckets, 0);
  for (std::uint64_t k : keys)
    for (int d = 0; d < kPasses; ++d) ++count[static_cast<std::size_t>(d) * buckets + digit(k, d)];
  std::vector<std::uint64_t> keys2;
  std::vector<std::uint32_t> values2;
  AssignOnHugePages(keys2, keys.size(), std::uint64_t{0});
  AssignOnHugePages(values2, values.size(), std::uint32_t{0});
  for (int d = 0; d < kPasses; ++d) {
    std::size_t* next = count.data() + static_cast<std::size_t>(d) * buckets;
    if (next[digit(keys[0], d)] == keys.size()) continue;
    std::size_t sum = 0;
    for (std::size_t b = 0; b < buckets; ++b) sum += std::exchange(next[b], sum);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::size_t at = next[digit(keys[i], d)]++;
      keys2[at] = keys[i];
      values2[at] = values[i];
    }
    keys.swap(keys2);
    values.swap(values2);
  }
}

}  // namespace

void StableSortByKey(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values) {
  if (keys.size() != values.size())
    throw std::invalid_argument("StableSortByKey: keys and values differ in size");
  if (keys.empty()) return;
  // Only the bits below the highest one in which the keys differ need passes (above it all keys
  // agree): grid keys span ~27 bits, seed-score float bits 32, of the 64. The passes are as few
  // as 11-bit digits allow, and their digits as narrow as those passes allow (27 bits: three of 9,
  // 512 buckets, so the two arrays' scatter targets stay within L1 and L2).
  std::uint64_t all_or = 0, all_and = ~std::uint64_t{0};
  for (std::uint64_t k : keys) all_or |= k, all_and &= k;
  const auto bits = static_cast<int>(std::bit_width(all_or ^ all_and));
  if (bits == 0) return;  // all keys equal: stable means unchanged
  constexpr int kMaxBits = 11;
  const int passes = (bits + kMaxBits - 1) / kMaxBits;
  const int width = (bits + passes - 1) / passes;
  switch (passes) {
    case 1:
      return RadixPasses<1>(keys, values, width);
    case 2:
      return RadixPasses<2>(keys, values, width);
    case 3:
      return RadixPasses<3>(keys, values, width);
    case 4:
      return RadixPasses<4>(keys, values, width);
    case 5:
      return RadixPasses<5>(keys, values, width);
    default:
      return RadixPasses<6>(keys, values, width);
  }
}

}  // namespace facet::search
