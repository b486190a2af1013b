#pragma once
// Cells on a grid segment, shared by the likelihood field (occluded free space) and the occupancy
// grid (misses along each beam).
#include <cstdlib>

namespace facet::scanmatch::detail {

/// Calls f(x, y) for every cell on the segment from (x0, y0) to (x1, y1), the end cell excluded
/// (Bresenham). The caller bounds-checks when the segment may leave its grid.
template <class F>
void ForEachCellOnRay(int x0, int y0, int x1, int y1, F&& f) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  while (x0 != x1 || y0 != y1) {
    f(x0, y0);
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

}  // namespace facet::scanmatch::detail
