#pragma once
// Internal: the square cells (edge `cell`, aligned to integer multiples of it) covered by the
// concave outline of a 2D point set (polygon::OutlinePointSet), so that sampling gaps between
// scan lines are filled while holes and notches of the outline (windows, door gaps) stay open.
// Shared by the cube mesh and the door finder.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace facet::semantic::detail {

struct CellRaster {
  double cell = 0.05;      ///< [m]
  long first_i = 0;        ///< index of column 0 (cell i covers [i·cell, (i + 1)·cell))
  long first_j = 0;        ///< index of row 0
  long columns = 0, rows = 0;
  std::vector<std::uint8_t> occupied;  ///< rows × columns, row-major
  bool too_large = false;   ///< the outline's bounding box exceeds max_cells: nothing rasterized

  bool At(long c, long r) const { return occupied[static_cast<std::size_t>(r * columns + c)] != 0; }
};

/// `rms_m`: the points' RMS distance to their plane (the outline's simplification noise term).
CellRaster RasterizeOutline(const std::vector<Eigen::Vector2d>& points, double cell, double rms_m,
                            std::size_t max_cells);

}  // namespace facet::semantic::detail
