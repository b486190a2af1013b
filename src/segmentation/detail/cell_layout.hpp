#pragma once
// Geometry of the cell grid of the cell-level grower and its pixel-label stage.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "cell_workspace.hpp"
#include "facet/core/plane.hpp"
#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"
#include "region_grower.hpp"

namespace facet::detail {

struct CellLayout {
  std::uint32_t width = 0, height = 0;  ///< image [px]
  std::uint32_t size = 0;               ///< cell side [px]
  std::uint32_t cols = 0, rows = 0;     ///< cells
  /// The grid of `size`-pixel cells over a width × height image (partial cells at the right and
  /// bottom edges).
  static CellLayout Of(std::uint32_t width, std::uint32_t height, std::uint32_t size) {
    return {width, height, size, (width + size - 1) / size, (height + size - 1) / size};
  }
  std::uint32_t count() const { return cols * rows; }
  std::uint32_t U0(std::uint32_t c) const { return (c % cols) * size; }
  std::uint32_t V0(std::uint32_t c) const { return (c / cols) * size; }
  std::uint32_t U1(std::uint32_t c) const { return std::min(U0(c) + size, width); }
  std::uint32_t V1(std::uint32_t c) const { return std::min(V0(c) + size, height); }
  /// Calls f(pixel) for each pixel of cell c, row by row.
  template <class F>
  void ForEachPixel(std::uint32_t c, F&& f) const {
    const std::uint32_t u0 = U0(c), u1 = U1(c), v1 = V1(c);
    for (std::uint32_t v = V0(c); v < v1; ++v)
      for (std::uint32_t u = u0; u < u1; ++u) f(v * width + u);
  }
};

/// Step 5 of the cell grower: per-pixel labels from the cells' regions. `labels` holds 0 for
/// valid and kInvalidLabel for invalid pixels; `planes[k]` is region k's plane (index 0 unused).
/// `moments` receives the moments of each region's labelled pixels (index k−1 for region k).
void LabelCellPixels(const PointCloud& cloud, const CellLayout& layout, const GrowRule& rule,
                     const std::vector<Plane>& planes, CellGrowWorkspace::Buffers& b,
                     std::vector<std::uint32_t>& labels, std::vector<PlaneAccumulator>& moments);

/// Step 6: if more than θ valid pixels are still unlabelled (`free` of them: the valid pixels less
/// the counts of b.region_moments, which step 5 fills with each labelled pixel once), the pixel
/// grower (seed 000's algorithm 1, the same RegionGrower) grows over them, seeds in raster order;
/// its regions of more than θ pixels are appended to b.region_moments and labelled in `labels`.
void GrowLeftovers(const PointCloud& cloud, const GrowRule& rule, std::size_t theta, std::size_t free,
                   std::vector<std::uint32_t>& labels, CellGrowWorkspace::Buffers& b);

}  // namespace facet::detail
