#pragma once
// After boundary refinement, organized clouds: a region's points that lie in no 3×3 pixel square
// of that region (morphological opening; unexplained and invalid pixels do not break a square, a
// majority of its pixels must be the region's), within γ of the plane of a neighbouring region
// and no farther from it than from their own plane, join that region. This returns the strips
// one or two pixels wide that a region leaves along the line where its plane cuts through another
// surface (a box face's plane across the table it stands on): their points are on both planes,
// so the nearer-plane rule cannot decide, and they are too thin to be a surface of the region.
// Thin parts that are nearer their own plane (table legs, window frames) stay. Decided from the
// labels as they were before the pass (moves are applied after the scan).
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"
#include "neighborhoods.hpp"
#include "refine.hpp"
#include "region_grower.hpp"

namespace facet::detail {

inline void AbsorbThinStrips(const std::vector<Eigen::Vector3f>& points, std::uint32_t width, std::uint32_t height,
                             std::vector<std::uint32_t>& labels, std::vector<PlaneAccumulator>& regions,
                             const GrowRule& rule) {
  constexpr int kHalf = 1;  // 3×3 squares
  if (regions.size() < 2 || width < 2 * kHalf + 1 || height < 2 * kHalf + 1) return;
  std::vector<Plane> planes(regions.size() + 1);
  for (std::size_t k = 0; k < regions.size(); ++k) planes[k + 1] = regions[k].Fit().plane;
  auto is_plane = [](std::uint32_t l) { return l != 0 && l != kInvalidLabel; };
  const std::vector<std::uint32_t>& before = labels;  // moves are applied after the scan
  const auto W = static_cast<int>(width), H = static_cast<int>(height);
  auto at = [&](int u, int v) { return before[static_cast<std::size_t>(v) * width + static_cast<std::size_t>(u)]; };
  // Is the square with top-left (u0, v0) inside the image and of label a, unexplained and invalid
  // pixels aside (noise punches holes into real surfaces), with a majority of a?
  auto square_of = [&](int u0, int v0, std::uint32_t a) {
    if (u0 < 0 || v0 < 0 || u0 + 2 * kHalf >= W || v0 + 2 * kHalf >= H) return false;
    int own = 0;
    for (int v = v0; v <= v0 + 2 * kHalf; ++v)
      for (int u = u0; u <= u0 + 2 * kHalf; ++u) {
        const std::uint32_t l = at(u, v);
        if (l == a)
          ++own;
        else if (is_plane(l))
          return false;
      }
    return 2 * own > (2 * kHalf + 1) * (2 * kHalf + 1);
  };
  std::vector<std::uint8_t> interior;
  MarkInterior(before, width, height, interior);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> moves;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width + static_cast<std::size_t>(u);
      const std::uint32_t a = before[i];
      if (!is_plane(a)) continue;
      if (interior[i]) continue;  // all 8 neighbours of the region: the common case
      // The nearest neighbouring plane (8-neighbourhood, within δ) this point lies on.
      const Eigen::Vector3d p = points[i].cast<double>();
      std::uint32_t target = 0;
      double best = std::numeric_limits<double>::infinity();
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
          const std::size_t j = static_cast<std::size_t>(vv) * width + static_cast<std::size_t>(uu);
          const std::uint32_t b = before[j];
          if (b == a || !is_plane(b) || !((points[j] - points[i]).squaredNorm() < rule.delta_sq)) continue;
          const double d = std::abs(planes[b].SignedDistance(p));
          if (d < best) {
            best = d;
            target = b;
          }
        }
      if (target == 0) continue;  // interior point
      const double gamma = rule.noise_aware ? rule.k_gamma * rule.noise.Sigma((p - rule.sensor).norm()) : rule.gamma;
      if (!(best < gamma)) continue;  // not on the neighbouring plane
      if (best > std::abs(planes[a].SignedDistance(p))) continue;  // nearer to its own plane
      bool in_opening = false;
      for (int v0 = v - 2 * kHalf; v0 <= v && !in_opening; ++v0)
        for (int u0 = u - 2 * kHalf; u0 <= u && !in_opening; ++u0) in_opening = square_of(u0, v0, a);
      if (!in_opening) moves.emplace_back(static_cast<std::uint32_t>(i), target);
    }
  for (const auto& move : moves) {
    const Eigen::Vector3d p = points[move.first].cast<double>();
    regions[labels[move.first] - 1].Remove(p);
    regions[move.second - 1].Add(p);
    labels[move.first] = move.second;
  }
}

}  // namespace facet::detail

namespace facet::detail {

/// The boundary passes every growing method runs after merging: nearer-plane refinement, then
/// (on the image grid only) the thin-strip pass.
template <class ForEachNeighbor>
void RefineRegions(const PointCloud& cloud, std::vector<std::uint32_t>& labels, std::vector<PlaneAccumulator>& regions,
                   const GrowRule& rule, ForEachNeighbor&& neighbors) {
  RefineBoundaries(cloud.points, labels, regions, rule, neighbors);
  if constexpr (std::is_same_v<std::decay_t<ForEachNeighbor>, ImageNeighbors>)
    AbsorbThinStrips(cloud.points, cloud.width, cloud.height, labels, regions, rule);
}

}  // namespace facet::detail
