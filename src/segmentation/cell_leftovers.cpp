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
  for (std::uint32_t i = 0; i < n; ++i) {
    i = NextFree(labels, i);
    if (i == n) break;
    if (tried[i]) continue;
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
