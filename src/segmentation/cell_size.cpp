// The cell grower's cell side from the frame (detail/cell_size.hpp).
#include "detail/cell_size.hpp"

#include <algorithm>

namespace facet::detail {

CleanCellShares CountCleanCells(const CellLayout& fine, const std::vector<RasterSums>& sums) {
  std::uint32_t fine_held = 0, fine_spoilt = 0, coarse_held = 0, coarse_spoilt = 0;
  for (std::uint32_t c = 0; c < fine.count(); ++c) {
    fine_held += sums[c].inner_pairs > 0 ? 1u : 0u;
    fine_spoilt += sums[c].jumps > 0 ? 1u : 0u;
  }
  const std::uint32_t cols = (fine.cols + 1) / 2, rows = (fine.rows + 1) / 2;  // the grid of side 2s
  for (std::uint32_t cv = 0; cv < rows; ++cv)
    for (std::uint32_t cu = 0; cu < cols; ++cu) {
      std::uint32_t pairs = 0, jumps = 0;
      for (std::uint32_t b = 0; b < 2; ++b)
        for (std::uint32_t a = 0; a < 2; ++a) {
          const std::uint32_t u = 2 * cu + a, v = 2 * cv + b;
          if (u >= fine.cols || v >= fine.rows) continue;
          const RasterSums& s = sums[v * fine.cols + u];
          pairs += s.inner_pairs;
          jumps += s.jumps;
          if (a == 1) pairs += s.left_pairs, jumps += s.left_pairs - s.left_near;  // left/right border
          if (b == 1) pairs += s.top_pairs, jumps += s.top_pairs - s.top_near;     // upper/lower border
        }
      coarse_held += pairs > 0 ? 1u : 0u;
      coarse_spoilt += jumps > 0 ? 1u : 0u;
    }
  CleanCellShares c;
  if (fine_held > 0) c.fine = 1.0 - static_cast<double>(fine_spoilt) / static_cast<double>(fine_held);
  if (coarse_held > 0) c.coarse = 1.0 - static_cast<double>(coarse_spoilt) / static_cast<double>(coarse_held);
  return c;
}

void CoarsenCells(const CellLayout& fine, const std::vector<RasterSums>& sums, std::vector<RasterSums>& coarse) {
  const std::uint32_t cols = (fine.cols + 1) / 2, rows = (fine.rows + 1) / 2;
  coarse.assign(static_cast<std::size_t>(cols) * rows, RasterSums{});
  for (std::uint32_t cv = 0; cv < rows; ++cv)
    for (std::uint32_t cu = 0; cu < cols; ++cu) {
      RasterSums& c = coarse[cv * cols + cu];
      bool have_ref = false;
      for (std::uint32_t b = 0; b < 2; ++b)
        for (std::uint32_t a = 0; a < 2; ++a) {
          const std::uint32_t u = 2 * cu + a, v = 2 * cv + b;
          if (u >= fine.cols || v >= fine.rows) continue;
          const RasterSums& s = sums[v * fine.cols + u];
          c.inner_pairs += s.inner_pairs;
          c.jumps += s.jumps;
          if (a == 1) c.inner_pairs += s.left_pairs, c.jumps += s.left_pairs - s.left_near;
          if (b == 1) c.inner_pairs += s.top_pairs, c.jumps += s.top_pairs - s.top_near;
          if (a == 0) {  // the 2s cell's left border
            c.left_pairs = static_cast<std::uint16_t>(c.left_pairs + s.left_pairs);
            c.left_near = static_cast<std::uint16_t>(c.left_near + s.left_near);
          }
          if (b == 0) {  // its upper border
            c.top_pairs = static_cast<std::uint16_t>(c.top_pairs + s.top_pairs);
            c.top_near = static_cast<std::uint16_t>(c.top_near + s.top_near);
          }
          if (s.n == 0.0f) continue;
          if (!have_ref) c.ref = s.ref, have_ref = true;
          const float dx = s.ref.x() - c.ref.x(), dy = s.ref.y() - c.ref.y(), dz = s.ref.z() - c.ref.z();
          c.n += s.n;
          c.sx += s.sx + s.n * dx;
          c.sy += s.sy + s.n * dy;
          c.sz += s.sz + s.n * dz;
          c.sxx += s.sxx + 2.0f * dx * s.sx + s.n * dx * dx;
          c.sxy += s.sxy + dx * s.sy + s.sx * dy + s.n * dx * dy;
          c.sxz += s.sxz + dx * s.sz + s.sx * dz + s.n * dx * dz;
          c.syy += s.syy + 2.0f * dy * s.sy + s.n * dy * dy;
          c.syz += s.syz + dy * s.sz + s.sy * dz + s.n * dy * dz;
          c.szz += s.szz + 2.0f * dz * s.sz + s.n * dz * dz;
        }
    }
}

bool MayDoubleCellSide(std::uint32_t width, std::uint32_t height, std::size_t theta, std::uint32_t s) {
  const std::uint32_t twice = 2 * s;
  return twice <= 8 && std::size_t{twice} * twice <= theta && twice * 16 <= std::min(width, height);
}

}  // namespace facet::detail
