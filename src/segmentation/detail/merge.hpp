#pragma once
// Merging of regions that are one plane: an object in front cuts a surface apart in the image, or
// growing stops where a slightly curved surface leaves γ and a second seed grows the rest. Two
// regions merge when the plane MSE of their union stays below ε (exact, from the moments), best
// pairs first.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "facet/core/plane_accumulator.hpp"
#include "region_grower.hpp"

namespace facet::detail {

/// Mean squared distance of the moments' points to `plane` [m²], from the moments.
inline double MeanSquaredDistance(const PlaneAccumulator& m, const Plane& plane) {
  const double offset = plane.SignedDistance(m.Centroid());
  return plane.normal.dot(m.Covariance() * plane.normal) + offset * offset;
}

/// Scratch of MergeRegionPairs (kept across frames by the cell grower: no allocation in steady state).
struct MergeScratch {
  std::vector<std::pair<double, std::uint64_t>> ranked;
  std::vector<std::uint32_t> root, new_id;
  std::vector<PlaneAccumulator> kept;
};

/// Merges the given candidate pairs (a << 32 | b, region ids 1-based, a < b) where they are one
/// plane, best (lowest union MSE) first, and relabels `labels` (ids; 0 and kInvalidLabel stay).
inline void MergeRegionPairs(std::vector<std::uint32_t>& labels, std::vector<PlaneAccumulator>& regions,
                             const GrowRule& rule, const std::vector<std::uint64_t>& pairs, MergeScratch& scratch) {
  auto is_plane = [](std::uint32_t l) { return l != 0 && l != kInvalidLabel; };
  auto epsilon_of = [&](const PlaneAccumulator& m) {
    if (!rule.noise_aware) return rule.epsilon;
    const double s = rule.noise.Sigma((m.Centroid() - rule.sensor).norm());
    return rule.k_epsilon_sq * s * s;
  };
  // Both parts within ε of the union's plane P imply λ1(union) <= MSD(union, P) < ε, and
  // λ1 = det C / (λ2 λ3) >= det C / (tr C / 2)² for the covariance C: a pair whose bound is at
  // least ε cannot merge, and needs no eigen solve (most candidates of a fragmented image).
  auto no_plane_bound = [](const Eigen::Matrix3d& c) {
    const double half_trace = 0.5 * c.trace();
    return half_trace > 0.0 ? c.determinant() / (half_trace * half_trace) : 0.0;
  };
  auto merged_mse = [&](const PlaneAccumulator& a, const PlaneAccumulator& b) {
    PlaneAccumulator m = a;
    m += b;
    const Eigen::Matrix3d c = m.Covariance();
    const double bound = no_plane_bound(c);
    if (bound >= epsilon_of(m)) return bound;  // ranked after every pair that may merge
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(c, Eigen::EigenvaluesOnly);
    return es.eigenvalues()(0);
  };
  // Noise-aware mode: the union's plane may cost each part of n points only a little more than
  // the part's own plane: excess = MSD(part, union plane) − λ1(part) ≤ max(χ²₃(0.999) / n, 1/4)·σ²
  // (σ at the part's centroid). Under one plane n·excess/σ² is χ² with 3 degrees of freedom, so
  // the first term passes one plane split in two; the second (half a σ in RMS) leaves room for
  // real surfaces that are not quite planar or a noise model that is not quite right, where n·excess
  // of a large part exceeds any χ² quantile. Without it a far, noisy region (where ε = k_ε²σ² is
  // several cm wide) passes the ε tests together with objects half a metre off its plane whenever
  // one tilted plane threads them all (table legs and a wall seen edge-on 4.5 m away, simulated
  // Kinect room: excess 0.55σ² and 1.9σ²; one floor cut apart by the table: 0.09σ²).
  auto fits_like_own_plane = [&](const PlaneAccumulator& part, const Plane& plane) {
    constexpr double kChiSquare3Dof999 = 16.27, kExcessFloor = 0.25;
    const double s = rule.noise.Sigma((part.Centroid() - rule.sensor).norm());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(part.Covariance(), Eigen::EigenvaluesOnly);
    const double excess = MeanSquaredDistance(part, plane) - es.eigenvalues()(0);
    return excess <= std::max(kChiSquare3Dof999 / static_cast<double>(part.count()), kExcessFloor) * s * s;
  };
  auto& ranked = scratch.ranked;
  ranked.clear();
  for (std::uint64_t p : pairs) {
    const auto a = static_cast<std::uint32_t>(p >> 32), b = static_cast<std::uint32_t>(p & 0xFFFFFFFFu);
    ranked.emplace_back(merged_mse(regions[a - 1], regions[b - 1]), p);
  }
  std::sort(ranked.begin(), ranked.end());
  auto& root = scratch.root;
  root.resize(regions.size() + 1);
  std::iota(root.begin(), root.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  bool any = false;
  for (const auto& [mse_hint, p] : ranked) {
    const std::uint32_t a = find(static_cast<std::uint32_t>(p >> 32));
    const std::uint32_t b = find(static_cast<std::uint32_t>(p & 0xFFFFFFFFu));
    if (a == b) continue;
    PlaneAccumulator m = regions[a - 1];
    m += regions[b - 1];
    const double epsilon = epsilon_of(m);
    if (no_plane_bound(m.Covariance()) >= epsilon) continue;  // cannot merge (see no_plane_bound)
    // Each part must fit the union's plane within ε on its own: the union MSE alone hardly moves
    // when a small region joins a large one.
    const PlaneFit fit = m.Fit();
    if (!fit.valid) continue;
    if (!(MeanSquaredDistance(regions[a - 1], fit.plane) < epsilon) ||
        !(MeanSquaredDistance(regions[b - 1], fit.plane) < epsilon))
      continue;
    if (rule.noise_aware && !(fits_like_own_plane(regions[a - 1], fit.plane) &&
                              fits_like_own_plane(regions[b - 1], fit.plane)))
      continue;
    regions[a - 1] = m;
    root[b] = a;
    any = true;
  }
  if (!any) return;
  auto& new_id = scratch.new_id;
  new_id.assign(regions.size() + 1, 0);
  auto& kept = scratch.kept;
  kept.clear();
  for (std::uint32_t k = 1; k <= regions.size(); ++k)
    if (find(k) == k) {
      kept.push_back(regions[k - 1]);
      new_id[k] = static_cast<std::uint32_t>(kept.size());
    }
  for (std::uint32_t k = 1; k <= regions.size(); ++k) new_id[k] = new_id[find(k)];  // roots first, so in place
  for (auto& l : labels)
    if (is_plane(l)) l = new_id[l];
  regions.assign(kept.begin(), kept.end());  // fewer than before: no allocation
}

template <class ForEachNeighbor>
void MergeCoplanarRegions(const std::vector<Eigen::Vector3f>& points, std::vector<std::uint32_t>& labels,
                          std::vector<PlaneAccumulator>& regions, const GrowRule& rule,
                          ForEachNeighbor&& neighbors) {
  if (regions.size() < 2) return;
  // Every pair: parts of one surface may be cut apart in the image by an object in front.
  std::vector<std::uint64_t> pairs;  // (a << 32 | b), a < b, region ids 1-based
  for (std::uint32_t a = 1; a <= regions.size(); ++a)
    for (std::uint32_t b = a + 1; b <= regions.size(); ++b) pairs.push_back(std::uint64_t{a} << 32 | b);
  (void)points;
  (void)neighbors;
  MergeScratch scratch;
  MergeRegionPairs(labels, regions, rule, pairs, scratch);
}

}  // namespace facet::detail
