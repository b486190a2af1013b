#pragma once
// The cell grower's cell side from the frame itself (GrowConfig::grow_cell_size_px = 0): whether
// the raster pass at AutoCellSize's side s hands over to cells of side 2s.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cell_layout.hpp"
#include "cell_workspace.hpp"

namespace facet::detail {

/// The share of clean cells (no pixel pair inside farther apart than δ: a depth discontinuity or
/// an outlier) among the cells that hold a valid pixel pair, for the grid of side s and the grid
/// of side 2s; 1 where no cell holds a pair.
struct CleanCellShares {
  double fine = 1.0;    ///< c(s)
  double coarse = 1.0;  ///< c(2s)
};

/// c(s) and c(2s) from the raster sums of `fine` (side s). c(2s) is exact: a 2s cell's inner
/// pixel pairs are those of its (up to) four s cells and the pairs across their shared borders,
/// which the right and lower s cells hold as their left and top border pairs.
CleanCellShares CountCleanCells(const CellLayout& fine, const std::vector<RasterSums>& sums);

/// The raster sums of the grid of side 2s from those of `fine` (side s), without a second pass over
/// the image: n, the pair counts and the jumps exactly (as CountCleanCells adds them up), the
/// moments moved from each s cell's reference to the 2s cell's (its first s cell's with a valid
/// pixel: sub-cells in raster order) and added, in float: p − r' = (p − r) + (r − r'), so
/// Σ(p − r') = Σ(p − r) + n·d and Σ(p − r')(p − r')ᵀ = Σ(p − r)(p − r)ᵀ + d·Σ(p − r)ᵀ + Σ(p − r)·dᵀ +
/// n·d·dᵀ for d = r − r'. The same sums as a raster pass at 2s up to float rounding (not its bits).
void CoarsenCells(const CellLayout& fine, const std::vector<RasterSums>& sums, std::vector<RasterSums>& coarse);

/// The geometric bound of the doubled side: 2s <= 8, (2s)² <= θ and at least 16 cells of 2s along
/// the image's shorter side (half of AutoCellSize's 32: one doubling of its side).
bool MayDoubleCellSide(std::uint32_t width, std::uint32_t height, std::size_t theta, std::uint32_t s);

/// How the clean share falls with the cell side tells scattered defects from curves. Pixels
/// spoilt independently with probability q leave a cell of a pixels clean with (1 − q)^a, so
/// c(2s) = c(s)^4 (the area exponent: outliers, speckle); defects along curves (the edges of
/// objects, grazing strips) spoil the cells they cross, about twice as many of the coarse
/// grid's cells as of the fine one's (the length exponent): 1 − c(2s) ≈ 2 (1 − c(s)), so
/// c(2s) ≈ c(s)^2. The side doubles when the exponent k = ln c(2s) / ln c(s) is at most 3, the
/// midpoint between the two models: the larger cells then lose about as much along the edges as
/// any cell size does. No defect at all (c(s) = 1): doubling; every fine cell spoilt: not.
inline bool CleanSharesAllowDoubling(const CleanCellShares& c) {
  if (c.fine >= 1.0) return true;
  return c.fine > 0.0 && c.coarse >= c.fine * c.fine * c.fine;
}

}  // namespace facet::detail
