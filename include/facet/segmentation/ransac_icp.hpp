#pragma once
/// \file Seed 003 §2 (Nüchter, Surmann, Hertzberg 2003): plane extraction mixing RANSAC and ICP.
/// A random untested point and two of its neighbours define a plane; every remaining point within
/// ε of it (eq. 2) is collected; above a limit (50 in the paper) the plane is refined by
/// point-to-plane ICP (fit the plane to the collected points, collect again, repeat), and its
/// points are marked and removed. This repeats until every point has been tested.
///
/// Planes are unbounded in the paper's mode: a plane collects every remaining point near it,
/// wherever it lies. The noise-aware mode by default collects only the part connected to the
/// seed and stops where it stops being one plane (`connected_collection`). A local pre-check (most of the seed's neighbours within ε of the hypothesis)
/// skips the global collection for seeds that are evidently not on a plane.
///
/// Noise-aware mode (beyond the paper), ε(p) = k·σ(r(p)); a plane is kept only if its inliers'
/// mean (distance / σ(r))² is consistent with one surface (`max_normalized_mse`): a k·σ slab
/// from a poor three-point hypothesis otherwise settles across a far corner, takes points of both
/// walls and passes the size limit.
///
/// `along_ray` (noise-aware only, off by default: on the real mOSD Kinect frames it lowers the
/// table's recall, docs/planes.md), beyond that:
/// - the hypothesis is first refit to the seed's window (`local_fit_radius`): three points a few
///   pixels apart fix no plane when σ(r) is as large as their spacing (Kinect at 4–5 m);
/// - ICP runs twice, first with the k·σ(r) slab (captures the surface from a rough plane), then,
///   among the captured points, with the slab along the ray, |distance| < k·σ(r)·|n·u| (u the
///   unit ray, |n·u| ≥ 0.1; a slab along the ray alone crawls from a rough plane): range
///   noise moves a point along its ray, so a grazing floor's points lie within a few mm of its
///   plane while a frontal wall's scatter by the full σ, and the plain slab of a grazing plane
///   takes a band of every wall it meets. A plane whose collection still changes after
///   `icp_iterations` is dropped (its seed's hypothesis was poor; other seeds try again);
/// - the one-surface check divides by σ(r)·|n·u|;
/// - after extraction, the boundary passes of the region grower (detail/refine.hpp,
///   thin_strips.hpp) give each point where two planes meet to the adjacent plane it fits best
///   in noise units (distance / |n·u|), with the planes refitted.
/// The paper's mode (noise_aware = false) is seed 003 as written.
#include <cstdint>

#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/noise_model.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "facet/segmentation/segmentation_result.hpp"

namespace facet {

struct RansacIcpConfig {
  double epsilon_m = 0.03;          ///< ε [m], > 0: max point-to-plane distance (eq. 2), fixed mode
  std::size_t min_points = 50;      ///< the limit [points], >= 3: planes need more points than this
  std::size_t icp_iterations = 10;  ///< [-], >= 1: max fit / collect rounds of the refinement
  std::size_t neighbors = 8;        ///< [points], 2..64: unorganized clouds, the seed's kd-tree neighbours
  std::uint32_t pixel_step = 2;     ///< [px], 1..16: organized clouds, neighbours sit this far away
  double min_local_support = 0.5;   ///< [-], [0, 1]: share of the seed's neighbours within ε
  bool noise_aware = false;         ///< ε(p) = epsilon_sigmas·σ(r(p)) instead of epsilon_m
  RangeNoiseModel noise = RangeNoiseModel::TimeOfFlight();  ///< σ(r) used when noise_aware
  double epsilon_sigmas = 3.0;                              ///< k [-], > 0
  /// [-], > 0: noise-aware mode, a plane is kept only if the mean of (distance / σ(r))² over its
  /// inliers is at most this (about 0.97 for one plane under the model, ε = 3σ truncating it;
  /// a plane bridging two surfaces scores higher). Beyond the paper.
  double max_normalized_mse = 1.5;
  /// R [pixel steps], 0..16: `along_ray` mode, the hypothesis is refit (3 rounds of least squares
  /// on the points within ε) to the seed's free points in a (2R+1)² window `pixel_step` apart
  /// (unorganized clouds: its kd-tree neighbours and theirs), and the seed is skipped unless
  /// `min_local_support` of them lie within ε of the result; 0 = off. 2 (a 9×9 pixel window at
  /// the default step) was the best of 2, 3, 4 on the simulated Kinect rooms (docs/planes.md).
  std::uint32_t local_fit_radius = 2;
  /// Noise-aware mode: local refit, converged two-stage ICP with the slab along the ray, and the
  /// grower's boundary passes (above). Off: the noise-aware mode as before 2026-12-14 session 10.
  bool along_ray = false;
  /// Noise-aware mode, the bounded, connected collection (beyond the paper; docs/planes.md
  /// "RANSAC + ICP: a bounded, connected collection"): a hypothesis collects only the free points
  /// within ε that are connected to the seed (8-neighbourhood of the range image; unorganized
  /// clouds: the `neighbors` kd-tree neighbours), grown outward from the seed, and the growth stops
  /// where the collection stops being one plane under the noise model (the `max_normalized_mse`
  /// test on the grown part's own plane, checked as the part grows by half: the collection is cut
  /// back to the last part that passed). On a curved surface a start then costs its local patch
  /// instead of an unbounded slab, and the patch is kept as a plane. After extraction the
  /// grower's boundary passes give each point where two planes meet to the adjacent plane it fits
  /// best (as with `along_ray`). Off: unbounded planes, as in the paper. Ignored in the fixed-ε
  /// mode (no noise model to say what one plane is) and with `along_ray` (which keeps the
  /// unbounded slab: with both, the simulated Kinect room lost its table's side face).
  bool connected_collection = true;
  /// Noise-aware mode with `connected_collection` or `along_ray`, organized clouds: after the
  /// boundary passes, the local-offset test (LocalOffsetConfig, region_growing.hpp) with θ = the
  /// size limit `min_points`; released parts are tested as seeds again (in their order), then the
  /// coplanar merge and boundary passes run again.
  LocalOffsetConfig local_offsets;
  std::uint64_t seed = 0;                                   ///< seeds the order in which points are tested
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const RansacIcpConfig& config);

SegmentationResult ExtractPlanesRansacIcp(const PointCloud& cloud, const RansacIcpConfig& config = {});

}  // namespace facet
