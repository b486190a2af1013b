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
  std::vector<std::pair<double, std::uint32_t>> ranked;  ///< (union MSE or its bound, index into the pairs)
  std::vector<std::uint8_t> hopeless;  ///< per pair: its parts as ranked cannot merge
  std::vector<std::uint8_t> grown;     ///< per region: its moments changed since the ranking
  std::vector<std::uint32_t> root, new_id;
  std::vector<PlaneAccumulator> kept;
};

/// Merges the given candidate pairs (a << 32 | b, region ids 1-based, a < b, ascending and unique as
/// both callers build them) where they are one plane, best (lowest union MSE) first, and relabels
/// `labels` (ids; 0 and kInvalidLabel stay).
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
  // The same implication with λ1 itself: MSD(union, P) is the parts' count-weighted mean of
  // MSD(part, P), and no plane's MSD is below λ1. computeDirect's λ1 and the MSD sums are exact to
  // a few units in the last place of the covariance's scale (tr C); 10⁻¹² tr C (≈ 4500 such units)
  // keeps a pair whose λ1 is that close above ε for the full test.
  auto no_plane_lambda = [](double lambda1, double epsilon, const Eigen::Matrix3d& c) {
    constexpr double kRoundingSlack = 1e-12;
    return lambda1 - epsilon >= kRoundingSlack * c.trace();
  };
  // A tighter bound for a union that was not ranked (its parts grew since): λ1 is the smallest root
  // of p(x) = x³ − t x² + c₂ x − det C (t = tr C, c₂ the sum of the principal 2×2 minors). p is
  // concave on [0, λ1] (p'' = 6x − 2t < 0 below t/3 ≥ λ1) with p(0) = −det C < 0, so Newton steps
  // from 0 stay below λ1: x₁ = det C / c₂, then x₂. Rounding of det C and c₂ (entries up to t)
  // moves x₂ by a few units in the last place of t³ / c₂; 10⁻¹² t³ / c₂ covers it.
  auto no_plane_newton = [](const Eigen::Matrix3d& c, double epsilon) {
    constexpr double kRoundingSlack = 1e-12;
    const double t = c.trace();
    const double c2 = c(0, 0) * c(1, 1) - c(0, 1) * c(0, 1) + c(0, 0) * c(2, 2) - c(0, 2) * c(0, 2) +
                      c(1, 1) * c(2, 2) - c(1, 2) * c(1, 2);
    if (!(c2 > 0.0) || !(t > 0.0)) return false;
    const double det = c.determinant();
    const double x1 = det / c2;
    const double slope = (3.0 * x1 - 2.0 * t) * x1 + c2;
    if (!(slope > 0.0)) return false;
    const double x2 = x1 - (((x1 - t) * x1 + c2) * x1 - det) / slope;
    return x2 - epsilon >= kRoundingSlack * t * (t * t / c2);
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
  // Ranking: each pair's union MSE λ1, or its bound where that is at least ε (ranked after every
  // pair that may merge); `hopeless` records the pairs that cannot merge as ranked. Ties keep the
  // pairs' order (indices ascend with the pairs).
  auto& ranked = scratch.ranked;
  auto& hopeless = scratch.hopeless;
  ranked.clear();
  hopeless.assign(pairs.size(), 0);
  for (std::uint32_t i = 0; i < pairs.size(); ++i) {
    const std::uint64_t p = pairs[i];
    const auto a = static_cast<std::uint32_t>(p >> 32), b = static_cast<std::uint32_t>(p & 0xFFFFFFFFu);
    PlaneAccumulator m = regions[a - 1];
    m += regions[b - 1];
    const Eigen::Matrix3d c = m.Covariance();
    const double epsilon = epsilon_of(m);
    const double bound = no_plane_bound(c);
    if (bound >= epsilon) {
      ranked.emplace_back(bound, i);
      hopeless[i] = 1;
      continue;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(c, Eigen::EigenvaluesOnly);
    const double lambda1 = es.eigenvalues()(0);
    ranked.emplace_back(lambda1, i);
    hopeless[i] = no_plane_lambda(lambda1, epsilon, c) ? 1 : 0;
  }
  std::sort(ranked.begin(), ranked.end());
  auto& root = scratch.root;
  root.resize(regions.size() + 1);
  std::iota(root.begin(), root.end(), 0u);
  auto& grown = scratch.grown;  // a root that took another region in (every absorbed region's root is grown)
  grown.assign(regions.size() + 1, 0);
  auto find = [&](std::uint32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  bool any = false;
  for (const auto& [mse_hint, i] : ranked) {
    const std::uint64_t p = pairs[i];
    const std::uint32_t a = find(static_cast<std::uint32_t>(p >> 32));
    const std::uint32_t b = find(static_cast<std::uint32_t>(p & 0xFFFFFFFFu));
    if (a == b) continue;
    // Both parts as ranked: the ranking's union, on the same values, already decided the bounds.
    const bool as_ranked = !grown[a] && !grown[b];
    if (as_ranked && hopeless[i]) continue;
    PlaneAccumulator m = regions[a - 1];
    m += regions[b - 1];
    const double epsilon = epsilon_of(m);
    if (!as_ranked) {  // cannot merge (see no_plane_bound and no_plane_newton)
      const Eigen::Matrix3d c = m.Covariance();
      if (no_plane_bound(c) >= epsilon || no_plane_newton(c, epsilon)) continue;
    }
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
    grown[a] = 1;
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
