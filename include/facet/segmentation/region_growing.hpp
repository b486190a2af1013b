#pragma once
/// \file Plane segmentation by incremental region growing (seed 000 algorithm 1, §IV).
///
/// A region starts at an unassigned seed point and grows by the candidate nearest to it (a
/// priority queue on the distance to the region point that proposed it). A candidate p' joins when
///   ‖p' − q‖ < δ (q: the proposing region point),  MSE(R ∪ {p'}) < ε,  dist(p', plane(R)) < γ.
/// Moments are updated in O(1) per point (PlaneAccumulator). Regions of more than θ points are
/// kept, the others are dissolved (their points stay unexplained but may join later regions).
///
/// Speed: a cell-level planarity pre-pass (after CAPE / PEAC), see GrowConfig::cell_size_px.
/// Exactness: the MSE test is exact (an O(1) upper bound from the current plane is tried first,
/// the eigen solve only when that bound does not already decide). The γ test uses the region's
/// plane refitted whenever the region grew by `refit_fraction` (0 = after every point, as in the
/// paper).
#include <cstdint>

#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/noise_model.hpp"
#include "facet/segmentation/segmentation_result.hpp"

namespace facet {

/// The acceptance thresholds of seed 000 (defaults: its SR-3000 values) and the noise-aware mode.
struct GrowThresholds {
  double delta_m = 0.1;       ///< δ [m], > 0: max distance of a candidate to the region point proposing it
  double epsilon_m2 = 0.001;  ///< ε [m²], > 0: max plane MSE of R ∪ {p'} (fixed mode)
  double gamma_m = 0.05;      ///< γ [m], > 0: max distance of p' to the region's plane (fixed mode)
  std::size_t theta = 100;    ///< θ [points], >= 2: only regions of more than θ points are kept
  /// Noise-aware mode: γ(p') = gamma_sigmas·σ(r(p')) and ε(R) = epsilon_sigmas²·mean σ²(r) over
  /// R ∪ {p'}, with r the distance to the sensor origin; gamma_m and epsilon_m2 are then unused.
  bool noise_aware = false;
  RangeNoiseModel noise = RangeNoiseModel::TimeOfFlight();  ///< σ(r) used when noise_aware
  double gamma_sigmas = 3.0;                                ///< k_γ [-], > 0
  double epsilon_sigmas = 2.0;                              ///< k_ε [-], > 0
  double refit_fraction = 0.05;  ///< [-], >= 0: refit the plane after the region grew by this fraction
};
void Validate(const GrowThresholds& thresholds);

/// Order in which start points (seeds) are tried.
enum class SeedOrder : std::uint8_t {
  kRandom,         ///< seed 000: a random unassigned point
  kFlattestFirst,  ///< lowest local plane MSE first (flat cells, or a point's k neighbours), then random
};

struct GrowConfig {
  GrowThresholds thresholds;
  bool share_intersection_points = false;  ///< points of an earlier plane may join a later one too
  /// After growing, a point where two planes meet moves to the plane it is nearer to (within γ
  /// and δ of that plane's points); the strip along an intersection otherwise goes to whichever
  /// region grew first. Then (organized clouds) a region's points in no 3×3 pixel square of that
  /// region join a neighbouring region when within γ of its plane and no farther from it than from
  /// their own: the strips one or two pixels wide that a region leaves where its plane cuts
  /// through another surface go back to that surface. Not applied with share_intersection_points (shared points are the intersection
  /// strip then).
  bool refine_boundaries = true;
  /// After growing, two regions merge when the plane MSE of their union is below ε (parts of one
  /// surface cut apart by an object in front, or split where it curves slightly). Not applied
  /// with share_intersection_points.
  bool merge_coplanar = true;
  std::uint64_t seed = 0;  ///< seeds the random choice of start points
  SeedOrder seed_order = SeedOrder::kFlattestFirst;
  /// Organized clouds only: side of the cells of the planarity pre-pass [px], 0 or 2..8. A cell is
  /// "flat" when at least half its pixels are inliers (valid, within γ of the cell's plane,
  /// δ-connected) with MSE < ε. With kFlattestFirst seeds come from flat cells first (lowest MSE
  /// first); the inliers of a flat cell join a region in one step when a bound proves that each
  /// of them passes the γ and ε tests. 0 disables this (with kRandom: the paper's algorithm).
  std::uint32_t cell_size_px = 8;
  /// Unorganized clouds only: candidates of a point are its k nearest neighbours that lie within δ
  /// (exact, ties by index: search::KNearestWithinRadius, a sorted voxel grid sized from the
  /// data); a large k gives the radius-δ neighbourhood.
  std::size_t max_neighbors = 8;  ///< k [points], 1..64
  /// Organized clouds: grow over cells instead of pixels, the fast path (GrowRegionsCells,
  /// facet/segmentation/cell_growing.hpp). seed_order, cell_size_px, refine_boundaries and
  /// share_intersection_points do not apply to it.
  bool grow_cells = false;
  /// Cell side of the cell grower [px], 2..16, or 0: from the frame, AutoCellSize(width, height, θ)
  /// or twice it where the image is large enough and its δ jumps lie along edges, not scattered
  /// over its surfaces (facet/segmentation/cell_growing.hpp).
  std::uint32_t grow_cell_size_px = 0;
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const GrowConfig& config);

/// Organized cloud (height > 1): candidates are the 8-neighbourhood in the range image. An
/// unorganized cloud is handed to GrowRegionsUnorganized.
SegmentationResult GrowRegionsOrganized(const PointCloud& cloud, const GrowConfig& config = {});
/// Any cloud (organization ignored): candidates from a voxel grid, see max_neighbors.
SegmentationResult GrowRegionsUnorganized(const PointCloud& cloud, const GrowConfig& config = {});

}  // namespace facet
