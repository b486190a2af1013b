#pragma once
// Random visiting order of the points (seeds) and the kd-tree neighbour table of unorganized clouds.
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::detail {

/// Calls f(i) once for every i in [0, n), in a pseudo-random order drawn from `rng`: a random start
/// and a random stride coprime to n (a full cycle, O(1) memory, no shuffle of n indices).
template <class F>
void ForEachInRandomOrder(std::size_t n, std::mt19937_64& rng, F&& f) {
  if (n == 0) return;
  std::uint64_t stride = 1;
  if (n > 2) {
    std::uniform_int_distribution<std::uint64_t> pick(n / 3, (2 * n) / 3);
    stride = pick(rng);
    while (std::gcd(stride, static_cast<std::uint64_t>(n)) != 1) ++stride;
  }
  std::uint64_t i = std::uniform_int_distribution<std::uint64_t>(0, n - 1)(rng);
  for (std::size_t t = 0; t < n; ++t) {
    f(static_cast<std::uint32_t>(i));
    i += stride;
    if (i >= n) i -= n;
  }
}

inline constexpr std::uint32_t kNoNeighbor = 0xFFFFFFFFu;

/// For each valid point the k nearest other points within `radius` (row of k entries, padded
/// with kNoNeighbor). Invalid points get empty rows.
std::vector<std::uint32_t> NeighborTable(const PointCloud& cloud, std::size_t k, float radius);

}  // namespace facet::detail
