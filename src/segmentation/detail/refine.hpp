#pragma once
// Boundary refinement after growing: a point where two regions meet joins the region whose plane
// is nearer (γ and δ still hold), with the planes fixed during a pass. Region growing hands
// a plane-intersection strip (width ≈ γ) to whichever region arrived first; this returns it.
// Each move lowers Σ |distance to own plane| (noise-aware: divided by the ray's cosine to the
// plane, below), so a pass's worklist empties. The planes are then
// refitted and the pass repeated (at most kRefineRounds): a region that lost a strip to its
// neighbour had its plane tilted by it, and only the refitted plane claims the strip back.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "facet/core/plane_accumulator.hpp"
#include "neighborhoods.hpp"
#include "region_grower.hpp"

namespace facet::detail {

/// Passes of boundary refinement, each with the planes refitted (the first uses the grown planes).
inline constexpr int kRefineRounds = 3;
/// Noise-aware scores divide by |n·u|, at least this (a ray within 6° of grazing the plane).
inline constexpr double kMinRayCosine = 0.1;

/// One pass with the planes fixed; returns the number of points moved. `queued` is all zero on
/// entry and on return.
template <class ForEachNeighbor>
std::size_t RefineBoundariesOnce(const std::vector<Eigen::Vector3f>& points, std::vector<std::uint32_t>& labels,
                                 std::vector<PlaneAccumulator>& regions, const GrowRule& rule,
                                 ForEachNeighbor& neighbors, std::vector<Plane>& planes,
                                 std::vector<std::uint8_t>& queued, std::vector<std::uint32_t>& work) {
  for (std::size_t k = 0; k < regions.size(); ++k) planes[k + 1] = regions[k].Fit().plane;
  auto is_plane = [&](std::uint32_t l) { return l != 0 && l != kInvalidLabel; };
  work.clear();
  std::size_t moved = 0;
  auto seed_pair = [&](std::uint32_t i, std::uint32_t j) {
    const std::uint32_t li = labels[i], lj = labels[j];
    if (li == lj || !is_plane(li) || !is_plane(lj)) return;
    if (!queued[i]) work.push_back(i);
    if (!queued[j]) work.push_back(j);
    queued[i] = queued[j] = 1;
  };
  if constexpr (std::is_same_v<std::decay_t<ForEachNeighbor>, ImageNeighbors>) {
    // The same pairs in the same order as ForEachPair: an interior pixel is in no pair of two labels.
    std::vector<std::uint8_t> interior;
    MarkInterior(labels, neighbors.width, neighbors.height, interior);
    for (std::uint32_t i = 0; i < points.size(); ++i)
      if (!interior[i]) neighbors.ForEachForward(i, [&](std::uint32_t j) { seed_pair(i, j); });
  } else if constexpr (std::is_same_v<std::decay_t<ForEachNeighbor>, TableNeighbors>) {
    // ForEachPair's pairs in its order, less the calls seed_pair would return from at once: rows
    // of points on no plane, and neighbours with the row's own label. The two tests on j are
    // combined without a branch: j > i is a coin toss per entry, the label test rarely true.
    const std::size_t k = neighbors.k;
    const std::size_t n = k == 0 ? 0 : neighbors.table->size() / k;
    const std::uint32_t* table = neighbors.table->data();
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t li = labels[i];
      if (!is_plane(li)) continue;
      const std::uint32_t* row = table + static_cast<std::size_t>(i) * k;
      // Most rows list only points of their own label: one OR over the row finds them (no j > i
      // mask per entry), and only the others are walked for their pairs.
      std::size_t m = 0;
      std::uint32_t differ = 0;
      for (; m < k && row[m] != kNoNeighbor; ++m) differ |= labels[row[m]] ^ li;
      if (differ == 0) continue;
      for (std::size_t t = 0; t < m; ++t) {
        const std::uint32_t j = row[t];
        const std::uint32_t forward = 0u - static_cast<std::uint32_t>(j > i);  // all ones when j > i
        if (((labels[j] ^ li) & forward) != 0) seed_pair(i, j);
      }
    }
  } else {
    neighbors.ForEachPair(seed_pair);
  }
  while (!work.empty()) {
    const std::uint32_t i = work.back();
    work.pop_back();
    queued[i] = 0;
    const std::uint32_t a = labels[i];
    const Eigen::Vector3d p = points[i].cast<double>();
    const Eigen::Vector3d ray = p - rule.sensor;
    const double range = ray.norm();
    // Noise-aware: range noise moves a point along its ray, so its distance to a plane of normal n
    // has σ·|n·u| (u the unit ray); the planes are compared by distance / |n·u| (σ is common).
    auto score = [&](const Plane& plane) {
      const double d = std::abs(plane.SignedDistance(p));
      if (!rule.noise_aware || !(range > 0.0)) return d;
      return d / std::max(std::abs(plane.normal.dot(ray)) / range, kMinRayCosine);
    };
    double best = score(planes[a]);
    std::uint32_t best_label = a;
    neighbors(i, [&](std::uint32_t j) {
      const std::uint32_t b = labels[j];
      if (!is_plane(b) || b == best_label || b == a) return;
      if (!((points[j] - points[i]).squaredNorm() < rule.delta_sq)) return;
      const double d = score(planes[b]);
      if (d < best) {
        best = d;
        best_label = b;
      }
    });
    if (best_label == a) continue;
    const double gamma = rule.noise_aware ? rule.k_gamma * rule.noise.Sigma(range) : rule.gamma;
    if (!(std::abs(planes[best_label].SignedDistance(p)) < gamma)) continue;
    labels[i] = best_label;
    regions[a - 1].Remove(p);
    regions[best_label - 1].Add(p);
    ++moved;
    neighbors(i, [&](std::uint32_t j) {  // a's points next to i may now be nearer to best_label
      if (labels[j] == a && !queued[j]) {
        queued[j] = 1;
        work.push_back(j);
      }
    });
  }
  return moved;
}

template <class ForEachNeighbor>
void RefineBoundaries(const std::vector<Eigen::Vector3f>& points, std::vector<std::uint32_t>& labels,
                      std::vector<PlaneAccumulator>& regions, const GrowRule& rule,
                      ForEachNeighbor&& neighbors) {
  if (regions.size() < 2) return;
  std::vector<Plane> planes(regions.size() + 1);
  std::vector<std::uint8_t> queued(points.size(), 0);
  std::vector<std::uint32_t> work;
  for (int round = 0; round < kRefineRounds; ++round)
    if (RefineBoundariesOnce(points, labels, regions, rule, neighbors, planes, queued, work) == 0) break;
}

}  // namespace facet::detail

