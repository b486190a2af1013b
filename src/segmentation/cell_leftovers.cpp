// Step 6 of the cell grower (cell_growing.hpp): the pixel grower over the pixels the cells left.
#include <algorithm>
#include <bit>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "detail/cell_grid.hpp"
#include "detail/cell_layout.hpp"
#include "detail/neighborhoods.hpp"

namespace facet::detail {

namespace {

// Step 5b's scan over the labels (most pixels are labelled by then): the first 0 at or after i
// (labels.size() when none), four at a time with SSE2.
std::uint32_t NextFree(const std::vector<std::uint32_t>& labels, std::uint32_t i) {
  const auto n = static_cast<std::uint32_t>(labels.size());
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  while (i + 4 <= n) {
    const int free = _mm_movemask_ps(_mm_castsi128_ps(
        _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(labels.data() + i)), zero)));
    if (free != 0) return i + static_cast<std::uint32_t>(std::countr_zero(static_cast<unsigned>(free)));
    i += 4;
  }
#endif
  while (i < n && labels[i] != 0) ++i;
  return i;
}

}  // namespace

// Step 5b: surfaces too thin or too small to hold a planar cell (a box top seen at a grazing
// angle: a strip a few pixels high) get no seed from the cells. If more than θ valid pixels are
// left unlabelled, the pixel grower (seed 000's algorithm 1, the same RegionGrower) grows over
// them, seeds in raster order; regions of more than θ pixels are added.
void GrowLeftovers(const PointCloud& cloud, const GrowRule& rule, std::size_t theta, std::size_t free,
                   std::vector<std::uint32_t>& labels, CellGrowWorkspace::Buffers& b) {
  if (free <= theta) return;
  auto& moments = b.region_moments;
  const CellGrid no_cells;
  RegionGrower grower(cloud.points, labels, rule, no_cells, std::move(b.leftover_grower));
  const ImageNeighbors neighbors{cloud.width, cloud.height};
  auto& tried = b.leftover_tried;
  tried.assign(labels.size(), 0);
  const auto n = static_cast<std::uint32_t>(labels.size());
  // A region grows over free pixels only, from a pixel to an 8-neighbour closer than δ (the
  // grower's own test, on the same floats): it cannot leave the seed's δ-connected component of
  // free pixels. A seed whose component has at most θ pixels cannot grow a region of more than θ
  // and is skipped (labels only turn from free to a region, so components only shrink while the
  // loop runs): the same regions, without the growth of seeds that end below θ (the grazing strips
  // and outlier specks the cells left). A flood from each seed not yet classified stops at θ + 1
  // pixels or at a pixel already known to lie in a large component, so each free pixel is visited
  // about once.
  enum : std::uint8_t { kUnknown = 0, kSmall = 1, kLarge = 2, kVisiting = 3 };
  auto& reach = b.leftover_reach;
  reach.assign(labels.size(), kUnknown);
  auto& visited = b.leftover_visited;
  auto component_is_small = [&](std::uint32_t seed) {
    if (reach[seed] != kUnknown) return reach[seed] == kSmall;
    visited.assign(1, seed);
    reach[seed] = kVisiting;
    bool large = false;
    for (std::size_t head = 0; head < visited.size() && !large; ++head) {
      const std::uint32_t q = visited[head];
      const Eigen::Vector3f& p = cloud.points[q];
      neighbors(q, [&](std::uint32_t j) {
        if (large || labels[j] != 0 || reach[j] == kVisiting || reach[j] == kSmall) return;
        if (!((cloud.points[j] - p).squaredNorm() < rule.delta_sq)) return;
        if (reach[j] == kLarge) {
          large = true;
          return;
        }
        reach[j] = kVisiting;
        visited.push_back(j);
      });
      large = large || visited.size() > theta;
    }
    for (std::uint32_t q : visited) reach[q] = large ? kLarge : kSmall;
    return !large;
  };
  for (std::uint32_t i = 0; i < n; ++i) {
    i = NextFree(labels, i);
    if (i == n) break;
    if (tried[i] || component_is_small(i)) continue;
    if (grower.Grow(i, neighbors) > theta && grower.moments().Fit().valid) {
      moments.push_back(grower.moments());
      const auto id = static_cast<std::uint32_t>(moments.size());
      for (std::uint32_t m : grower.members()) labels[m] = id;
    } else {
      for (std::uint32_t m : grower.members()) tried[m] = 1;
    }
  }
  b.leftover_grower = grower.Release();
}

}  // namespace facet::detail
