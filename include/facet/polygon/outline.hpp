#pragma once
/// \file Outlines of planar regions: a polygon (with holes) per connected part of each region.
///
/// Input contract: a cloud (organized or not), one label per point (0 = unexplained, k = plane k)
/// and the planes (planes[k − 1] for label k, n·p + d = 0).
///
/// Concave (default):
/// - Organized clouds: the region boundaries are traced on the label grid in one pass (4-connected
///   regions, every region's rings together), along the pixel edges: a vertex at each pixel corner
///   where the boundary turns, so a ring encloses exactly its pixels' squares (where two diagonal
///   pixels of a region touch, each ring's corner moves 1/64 px towards its own pixel: simple,
///   mutually disjoint rings by construction). Each vertex is lifted onto the plane along the
///   viewing ray through that pixel corner (the camera rays when the cloud carries matching
///   intrinsics; else those of a pinhole fitted to the points when it reproduces them within
///   0.05 px; else the directions of the corner's pixels' points, interpolated), so the lifted
///   ring encloses the union of the pixels' footprints on the plane: its area is theirs. Rings
///   certainly below their area filter (the lift of their image bounding box is) are dropped
///   before lifting. A region whose lifted rings are not valid falls back to the grid method.
/// - Unorganized clouds: the points, in the plane frame, fill an occupancy grid whose cell is
///   `grid_cell_factor` × the mean point spacing (estimated from the occupied area); one closing
///   step bridges sampling gaps; the grid is traced like the label grid.
/// Rings are then simplified by Douglas–Peucker, with a tolerance tied to what the boundary is
/// known to: the sampling step (a label boundary is only known to ±½ pixel, and segmentation
/// noise makes it ragged by about a pixel) and the range noise:
/// - organized: in the image, τ [px] per polygon from the sensor model (NoiseTolerancePixels,
///   below; `noise_tolerance`), or τ = simplify_pixels when `noise_tolerance` is false; the
///   simplified rings are lifted as above (a perspective map keeps them simple), each edge
///   refitted to the vertices it replaces; τ is also halved while the polygon's area moves by more
///   than max_area_change;
/// - grid: in the plane, τ = max(min_tolerance_m, simplify_pixels · cell, simplify_sigmas · rms)
///   with rms the region's RMS point-to-plane distance.
/// Organized: where a simplified edge would cross another edge (a shortcut across a narrow neck or
/// through a hole), only the Douglas–Peucker pieces of the crossing edges are split further, at
/// the same τ (RingSimplifier::Split); τ is halved for the whole polygon only when that does not
/// make it valid, or when its area is off. Grid method: a simplification that would make the
/// polygon invalid is retried with τ/2 (simplify.hpp). Both end, at worst, at the unsimplified
/// polygon.
///
/// Convex (seed 000 §III): the region's points in the plane frame, Graham's scan.
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/plane.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/polygon/plane_frame.hpp"
#include "facet/polygon/polygon2d.hpp"
#include "facet/segmentation/noise_model.hpp"

namespace facet::polygon {

enum class OutlineMethod : std::uint8_t { kConcave, kConvex };

struct OutlineConfig {
  OutlineMethod method = OutlineMethod::kConcave;
  /// Organized clouds: τ of each polygon from the sensor model (NoiseTolerancePixels: pixel
  /// footprint and σ(range) at the polygon's range and incidence); false: τ = simplify_pixels.
  bool noise_tolerance = true;
  RangeNoiseModel noise = RangeNoiseModel::TimeOfFlight();  ///< σ(r) [m] along the ray (as GrowConfig::noise)
  double footprint_pixels = 1.0;      ///< [px], > 0: term (i) of the noise τ, in pixel footprints
  double max_simplify_pixels = 4.0;   ///< [px], >= footprint_pixels: cap of the noise τ (grazing planes)
  double simplify_pixels = 1.0;       ///< [px or grid cells], >= 0: Douglas–Peucker τ (0: no simplification)
                                      ///< of the grid method, and of traced outlines unless noise_tolerance
  double max_area_change = 0.01;      ///< [-], >= 0: organized: simplified area within this fraction of the traced one
  double simplify_sigmas = 2.0;       ///< [-], >= 0: grid method: τ term in units of the region's RMS plane distance
  double min_tolerance_m = 0.0;       ///< [m], >= 0: grid method: lower bound of τ
  double min_polygon_area_m2 = 1e-3;  ///< [m²], >= 0: smaller connected parts are dropped
  double min_hole_area_m2 = 1e-3;     ///< [m²], >= 0: smaller holes are filled (noise, dropouts)
  double grid_cell_factor = 1.5;      ///< [-], >= 1: unorganized grid cell in units of the point spacing
  double grid_cell_m = 0.0;           ///< [m], >= 0: fixed unorganized grid cell (0 = automatic)
  std::size_t max_grid_cells = 4'000'000;  ///< [cells], >= 16: the automatic cell grows to stay below
  /// [threads], >= 0: threads for the outlines (organized: the label grid's trace in row bands, then
  /// each region's lifting and each part's simplification, repair and validity; else each region's
  /// grid or convex outline). 1 (default): serial, on the calling thread only, never competing with
  /// the caller's own threads. 0: oneTBB's default, the caller's current task arena (every core,
  /// or as many as an enclosing tbb::task_arena allows; called from a caller's own TBB loop, its
  /// tasks join that loop's arena: no extra threads). N > 1: N threads (the current arena when its
  /// concurrency is N, else a task arena made for the call, whose workers may join too late to help
  /// a call of a millisecond: prefer 0 inside an arena of N). Every value gives bit-identical
  /// output (each band, region and part is computed alone and gathered in the serial order).
  int threads = 1;
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const OutlineConfig& config);

/// The Douglas–Peucker τ [px] of a traced polygon from the sensor model. A boundary vertex on
/// the plane is uncertain by
///   (i)  the pixel footprint along the plane's tilt, α·r / cos θ [m] (α: angular resolution
///        [rad/px], r: range [m], θ: incidence angle between the ray and the plane's normal),
///        times footprint_pixels, and
///   (ii) the range noise σ(r) [m] of `noise` (along the ray) projected onto the plane, σ(r)·sin θ
///        (the part that lies in the plane: largest at grazing incidence);
/// e = √((footprint_pixels · α·r / cos θ)² + (σ(r)·sin θ)²) [m]. In the image, one pixel spans at
/// most α·r / cos θ on the plane (along the tilt), so τ = e / (α·r / cos θ) [px] keeps the
/// simplified boundary within e of the traced one in every direction:
///   τ = √(footprint_pixels² + (σ(r)·sin θ·cos θ / (α·r))²), capped at max_simplify_pixels.
/// `range_m` and `cos_incidence` are taken at the polygon's centroid; `footprint_m` = √(area on
/// the plane / area in pixels) [m/px] of the polygon's pixels, the mean footprint, α·r/√cos θ, from
/// which α·r = footprint_m·√cos θ (no camera model needed). Non-finite or non-positive inputs
/// give footprint_pixels.
double NoiseTolerancePixels(double range_m, double cos_incidence, double footprint_m, const OutlineConfig& config);

/// One polygon on its plane. Rings are in the seed 000 frame of `plane` (plane_frame.hpp).
struct PlanarPolygon {
  std::uint32_t plane_id = 0;  ///< the region's label
  Plane plane;
  PlaneFrame frame;            ///< PlaneFrame::Of(plane)
  Polygon2 polygon;            ///< [m] in frame coordinates; valid
};
/// The 3D vertices of a ring of `p` (on the plane).
std::vector<Eigen::Vector3d> RingToWorld(const PlanarPolygon& p, const Ring2& ring);

enum class OutlineStatus : std::uint8_t {
  kOk,            ///< at least one polygon
  kNoPoints,      ///< no valid point carries the label
  kTooFewPoints,  ///< fewer than 3 distinct points
  kCollinear,     ///< the points are on one line: no area
  kTooSmall,      ///< every part was below min_polygon_area_m2
  kBadPlane,      ///< the plane is not finite or its normal not unit length
};
/// "ok", "no_points", "too_few_points", "collinear", "too_small", "bad_plane".
std::string ToString(OutlineStatus status);

struct RegionOutline {
  std::uint32_t plane_id = 0;
  OutlineStatus status = OutlineStatus::kOk;
  std::size_t point_count = 0;           ///< valid points of the region
  double rms_plane_distance_m = 0.0;     ///< [m] RMS of n·p + d over the region's points
  double tolerance = 0.0;                ///< Douglas–Peucker τ used, largest over parts ([px] traced, [m] grid)
  bool used_grid_fallback = false;       ///< organized tracing gave invalid rings: grid method used
  std::vector<PlanarPolygon> polygons;   ///< one per connected part, largest first
};

struct OutlineResult {
  std::vector<RegionOutline> regions;  ///< regions[k − 1] for label k
  /// Every polygon of every region, in region order.
  std::vector<PlanarPolygon> AllPolygons() const;
};

/// The per-point pass over the labelled points: each region's valid point count and RMS plane
/// distance (the figures the segmentation and the model statistics report; the grid method's τ
/// uses the RMS), and whether any labelled point is unusable (not finite, or on an unusable plane).
/// Kept apart from the outlines so that its cost is measured apart (it reads every point).
struct RegionStatistics {
  std::vector<std::size_t> point_count;      ///< [label]: index 0 unused, size planes.size() + 1
  std::vector<double> rms_plane_distance_m;  ///< [label] [m]: 0 where no point or unusable plane
  bool all_usable = true;                    ///< every labelled point finite and on a usable plane
};
/// Throws std::invalid_argument when labels.size() != cloud.size() or a label exceeds planes.size().
RegionStatistics ComputeRegionStatistics(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                                         const std::vector<Plane>& planes);

/// Throws std::invalid_argument when labels.size() != cloud.size() or a label exceeds
/// planes.size(); degenerate regions get a status instead (never an invalid polygon).
OutlineResult ExtractOutlines(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                              const std::vector<Plane>& planes, const OutlineConfig& config = {});
/// The same with the statistics computed beforehand by ComputeRegionStatistics(cloud, labels,
/// planes) (the same inputs); throws std::invalid_argument when their sizes do not match planes.
OutlineResult ExtractOutlines(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                              const std::vector<Plane>& planes, const RegionStatistics& statistics,
                              const OutlineConfig& config = {});

/// The concave outline of one region from its points in the plane frame (the grid method).
struct PointSetOutline {
  std::vector<Polygon2> polygons;  ///< valid, largest first
  OutlineStatus status = OutlineStatus::kOk;
  double cell_m = 0.0;             ///< [m] grid cell used
};
/// `rms_m`: the points' RMS distance to their plane [m], the noise term of τ.
PointSetOutline OutlinePointSet(const std::vector<Eigen::Vector2d>& points, const OutlineConfig& config = {},
                                double rms_m = 0.0);

}  // namespace facet::polygon
