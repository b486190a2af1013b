#pragma once
/// \file The fast path of scale selection and of the fixed-radius neighbourhoods: moments from
/// multi-resolution voxel grids instead of kNN / radius searches (bench/classify,
/// docs/classification.md "Speed").
///
/// Every level holds (count, Σ q, Σ q qᵀ) per occupied cell in flat arrays sorted by cell, built
/// once per call in O(n) (one radix sort per chain of doublings, coarser levels merged from finer
/// ones); within a call each level's cube is computed once per distinct block and shared by the
/// query positions on it (the same numbers as recomputing it). A point's
/// neighbourhood "of radius r" is the cube of B³ cells (B = cells_per_side) of size 2h / B,
/// h = (√π / 2) r, whose centre is nearest to the point (within h / B per axis; a square of side
/// 2h has the area of the disc of radius r, so a surface has about the same count in both). The
/// cells are indexed by row (x) and column (x, y), so a cube costs B row lookups, a search per row
/// and short column scans, and one closed-form 3×3 eigen solve per scale, not a kNN search. (Trilinear weights over 3×3×3 cells, which would
/// centre the cube on the point, were tried first: weighting whole cells inflates the spread
/// along the axes where the point is mid-cell, so planes got a spurious curve-ness.)
///
/// The adaptive scale (eq. 18/20) runs on levels √2 apart in h: k is the count of a level's cube,
/// ρ = k / (π r²) with r the level's radius, the curvature κ = 2d/μ² with d the distance of the
/// point to the cube's plane and μ² ≈ (8/9)·mean squared distance to the point (exact for a
/// uniform disc), k* the count at r* (linear between levels), the damped k of eq. 20 picks the
/// level whose count is nearest; it stops when the level no longer changes.
///
/// Approximations against the exact path (SelectScales, MultiRadiusScales): an off-centre cube,
/// not a ball; discrete levels; fixed-radius neighbourhoods are not cut at
/// FixedScaleConfig::max_neighbors; and, with share_cell_m > 0, every point of one share cell gets
/// the scale computed at the centroid of that cell's points (the paper evaluates on 10 cm
/// voxels). Normals are turned towards the sensor per point.
#include <vector>

#include "facet/classify/features.hpp"
#include "facet/classify/scale_selection.hpp"

namespace facet::classify {

struct GridScaleConfig {
  /// [m], >= 0: the points of one cell of this size share one scale, computed at their centroid
  /// (0: every point its own).
  double share_cell_m = 0.05;
  double min_radius_m = 0.02;  ///< [m], > 0: smallest adaptive level (radius, not half-width)
  double max_radius_m = 4.0;   ///< [m], > min_radius_m, <= 1000 min_radius_m: largest adaptive level
  /// [cells], in [2, 8]: a neighbourhood is a cube of this many cells per side, centred within
  /// half a cell of the point: more is closer to a centred neighbourhood and costs cells³
  /// lookups (on the simulated fence 2 and 3 lost vegetation recall, see docs/classification.md).
  int cells_per_side = 4;
};
/// Throws std::invalid_argument naming the field.
void Validate(const GridScaleConfig& config);

/// SelectScales on grid moments (the tree is not needed). Same statuses; `k` is the cube's
/// count, `radius_m` the level's radius. Throws std::invalid_argument for a query out of
/// range, a bad config, or a cloud too large for its finest cell (extent / cell >= 2^21 − 16).
ScaleSelectionResult GridSelectScales(const PointCloud& cloud, const std::vector<std::size_t>& queries,
                                      const ScaleSelectionConfig& selection, const GridScaleConfig& grid);

/// MultiRadiusScales on grid moments: one grid per radius, one result per radius.
std::vector<ScaleSelectionResult> GridMultiRadiusScales(const PointCloud& cloud,
                                                        const std::vector<std::size_t>& queries,
                                                        const std::vector<double>& radii_m,
                                                        const FixedScaleConfig& fixed,
                                                        const GridScaleConfig& grid);

}  // namespace facet::classify
