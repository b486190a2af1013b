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

/// Noise-aware mode, organized clouds: the local-offset test after growing (beyond seed 000;
/// docs/planes.md, "Table faces, session 17"). A surface that lies within γ of a larger region's
/// plane but is offset from it (a table's 3 cm faces under its top, seen at |n·u| ≈ 0.2) is taken
/// whole by that region. Per pixel i of a region with plane n·x + d = 0, over the pixels j of the
/// same region in its w×w window:
///   Z_i = Σ s_j / (c · sqrt(Σ σ_j²)),  s_j = n·p_j + d,  σ_j = σ(r_j)·max(|n·u_j|, 0.1)
/// (σ_j: the noise of a point's distance to the plane when range noise moves it along its unit ray
/// u_j; c = median |s_j / σ_j| / 0.6745 over the region, its own robust scale in those units, so
/// that a sensor noisier than its model is not flagged everywhere). Under one plane with
/// independent noise Z_i ~ N(0, 1): noise averages out as 1/√n, a structural offset does not.
/// |Z_i| > z_α·s_Z flags a pixel, with z_α = Φ⁻¹(1 − α/(2N)) (two-sided, Bonferroni over the N
/// tested pixels) and s_Z = max(1, median |Z| / 0.6745) over all tested pixels of the frame, the
/// empirical null (Efron 2004): real sensors' errors are correlated in space (Kinect frames:
/// s_Z ≈ 4; simulated frames ≈ 1), and the test then only flags what stands out of the frame's
/// own spread. Flagged pixels of one sign, connected (8-neighbourhood, within δ) in parts of more
/// than θ points, are released and grown again into regions of their own; then the coplanar
/// merge (a part that is the same plane joins back) and the boundary passes run, and the test is
/// repeated (at most 3 rounds) while a round adds regions. Released points no new region takes
/// go back to their region. Regions of at most 2θ points are not tested.
struct LocalOffsetConfig {
  /// Noise-aware mode only (the fixed mode is seed 000 as written). Off by default: on the
  /// simulated rooms it lifts the table tops to 0.96–0.99 but the faces stay below 0.8, at up to
  /// 2× the instructions on a frame where it splits (docs/planes.md, "Table faces, session 17").
  bool enabled = false;
  std::uint32_t window_px = 5;  ///< w [px], odd, 3..15: side of the window
  double alpha = 0.05;          ///< α [-], in (0, 1): the chance of a false alarm anywhere in a frame
};
void Validate(const LocalOffsetConfig& config);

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
  /// Noise-aware mode, organized clouds, pixel grower: see LocalOffsetConfig. Not applied with
  /// share_intersection_points.
  LocalOffsetConfig local_offsets;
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
