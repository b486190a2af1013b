#pragma once
/// \file Iterative closest points (seed 003 §1.4): point to point with Horn's closed form, or point
/// to plane (linearised least squares on the target's normals), closest points from a kd-tree of
/// the target within a distance limit, robust kernels, an adaptive limit.
///
/// The result says whether the alignment can be trusted, not only whether the iteration stopped:
/// `converged` is true only when the updates fell below the tolerances AND enough of the source
/// found a partner (overlap) AND the problem was well conditioned (no direction of motion that
/// the matched geometry leaves free, e.g. sliding along a single plane or rotating about a line).
#include <cstddef>
#include <cstdint>
#include <string>

#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"

namespace facet::registration {

enum class IcpMetric : std::uint8_t {
  kPointToPoint,  ///< Horn's quaternion solution each iteration (seed 003 eq. 1)
  kPointToPlane,  ///< Σ (n_q · (T·p − q))², Gauss–Newton step on the target normals
  /// Generalized ICP (Segal, Haehnel & Thrun 2009, eq. 2; gicp.hpp): Σ dᵀ (C_q + R C_p Rᵀ)⁻¹ d,
  /// d = T·p − q, both clouds' plane covariances from normal_neighbors nearest with shape
  /// gicp_epsilon; Gauss–Newton step on SE(3). Partners from the kd-tree (target_search ignored).
  kPlaneToPlane,
};

/// How point-to-plane ICP finds each source point's partner (point to point always uses the kd-tree).
enum class IcpTargetSearch : std::uint8_t {
  /// The target's cells at plane_cell_voxels × the voxel, doubled level by level up to the first
  /// distance limit; each occupied cell keeps the plane of its points; a source point takes the
  /// plane of the finest cell it falls in: one hash probe per level, no kd-tree, no k-NN normals.
  /// Until the pose settles to 1 mm / 0.06° per iteration, the partner is instead the nearest
  /// centroid of the target's points per cell of plane_cell_voxels (kd-tree), with the plane of its
  /// cell, for coarse_match_points of the source: a kd-tree's reach far from the solution.
  /// A phase on the planes also ends (settled) when the pose comes back within the tolerances of
  /// one of its last four poses: a cycle as points change cells, which no further iteration ends.
  /// The degeneracy test (degeneracy_ratio) takes each pair's normal from the finest plane around it
  /// with at least normal_neighbors points (the kd-tree search's normal support): the normals of
  /// ~9-point cells are noisier and made a slid pose look constrained.
  kVoxelPlanes,
  /// The nearest target point (kd-tree) and its normal from the normal_neighbors nearest.
  kKdTree,
  /// kVoxelPlanes on at most auto_plane_points of the source; when that result is not kConverged,
  /// kKdTree from `initial` again (all max_match_points), whose result is returned. So a converged
  /// result costs the voxel planes' run, any other the kd-tree's too; IcpResult::target_search says
  /// which search gave it.
  kAuto,
  /// Projective data association (KinectFusion, Newcombe et al. 2011 §3.5) for an organized target:
  /// the target's camera model (facet::FitCameraModel: its own intrinsics when they reproduce its
  /// pixels within 0.5 px RMS, else least squares on u = fx·a + gx·a·r² + hx·a·r⁴ + cx, a = x/z,
  /// r² = a² + b², the same in v, b = y/z: a pinhole with radial distortion, in its sensor frame);
  /// when that model leaves more than 0.5 px RMS (real SR4000 frames: 0.6–1.5 px), a per-pixel ray
  /// table of the model's residuals corrects each projection; a source point's partner is, within
  /// the distance limit, the pixel it projects to where that pixel's patch is noisier than half a
  /// pixel's footprint (√λ1 > depth / 2f: a Kinect's far wall), else the nearest valid pixel in 3D
  /// among the 3×3 around its projection, with the plane
  /// (normal) of a patch of √normal_neighbors × √normal_neighbors pixels one reduction voxel apart at
  /// that pixel's depth (odd side: 5 × 5 for 20), of those within its half-diagonal in 3D (the
  /// kd-tree search's k-NN normals; computed on first use; without the 3D test a window across a
  /// depth edge mixed two surfaces), the half-diagonal measured with the samples' own spacing per
  /// axis (to the nearer sample beside the centre, 1–3.86× the fronto-parallel spacing), so that
  /// surfaces seen obliquely keep their planes. Its near phase runs coarse to fine over
  /// projective_levels source levels, and is also settled once a step on all points lowers χ² (in
  /// units of the residuals' variance) by less than 0.1, or when the pose comes back to within one
  /// standard deviation (under σ²·H⁻¹) of one of its last four poses. Far
  /// from the solution, and for the symmetry check, it runs as kVoxelPlanes (their far phase: nearest
  /// planar cell centroid for coarse_match_points of the source, until settled to 1 mm / 0.06°).
  /// A target that is not organized, or that neither the model nor the ray table maps to its pixels
  /// (90 % within 0.5 px), is aligned with kKdTree instead (IcpResult::target_search says which).
  kProjective,
};

enum class RobustKernel : std::uint8_t {
  kNone,   ///< least squares
  kHuber,  ///< w = 1 for |r| <= k, k/|r| beyond
  kTukey,  ///< w = (1 − (r/k)²)² for |r| <= k, 0 beyond
};

struct IcpConfig {
  IcpMetric metric = IcpMetric::kPointToPlane;
  /// [m], > 0: pairs farther apart are not used. With adaptive_limit this is the first
  /// iteration's limit, which then shrinks to adaptive_sigmas × the robust spread (1.4826·MAD) of
  /// the pair distances, never below min_correspondence_m and never growing.
  double max_correspondence_m = 1.0;
  bool adaptive_limit = true;
  double adaptive_sigmas = 3.0;        ///< [-], > 0
  double min_correspondence_m = 0.05;  ///< [m], > 0, <= max_correspondence_m
  /// [-], (0, 1]: the adaptive limit shrinks by at most this factor per iteration. Dropping it at
  /// once to 3σ of the first pairs (1 m → 17 cm on the SR-3000 room) cut off the box and table
  /// faces that fix the sideways motion before they were matched: 29 cm off, reported converged.
  double limit_shrink = 0.7;
  RobustKernel kernel = RobustKernel::kHuber;
  /// [m], >= 0: the kernel's k; 0 = from the residuals each iteration: 1.345 (Huber) or 4.685
  /// (Tukey) × 1.4826·median |r|.
  double kernel_scale_m = 0.0;
  std::size_t max_iterations = 100;        ///< [-], >= 1
  double translation_tolerance_m = 1e-5;   ///< [m], > 0: stop when an update moves less ...
  double rotation_tolerance_rad = 1e-5;    ///< [rad], > 0: ... and turns less than this
  /// [points], 3..64: target normals from the k nearest (10 is too few on LiDAR rings); for
  /// kPlaneToPlane the k of both clouds' covariances (Segal et al. 2009 use k = 20).
  std::size_t normal_neighbors = 20;
  /// [m]: source and target are reduced to one point (the centroid) per voxel of this size before
  /// matching; 0 keeps every point; negative (the default) = automatic: the source's bounding-box
  /// diagonal / 500 (2 cm for a 10 m room, 20 cm for a 100 m LiDAR scan). A spinning LiDAR's
  /// dense rings near the sensor look alike in both scans and pull full-density ICP towards the
  /// identity; an even density avoids that.
  double source_voxel_m = -1.0;
  /// [points], >= 6: with the automatic voxel, the voxel grows by 1.5× (up to 8 times) until the
  /// reduced source has at most this many points. The target is reduced with the same voxel.
  std::size_t max_source_points = 35000;
  double min_overlap = 0.2;  ///< [-], (0, 1]: matched share of the (reduced) source needed to converge
  /// [-], > 0: the alignment is degenerate when the smallest eigenvalue of the scaled 6×6 normal
  /// matrix is below this fraction of the largest (rotation scaled by the source's RMS radius).
  double degeneracy_ratio = 1e-2;
  /// kProjective (the default since session 16): organized targets whose camera model maps their
  /// pixels (range images: ToF, Kinect, simulated) are matched in their image; any other target
  /// (unorganized, a laser scan grid) falls back to kKdTree, as IcpResult::target_search reports.
  IcpTargetSearch target_search = IcpTargetSearch::kProjective;
  /// [points], >= 6: kAuto's source points on the voxel planes (every n-th; also capped by
  /// max_match_points when that is set). 5000: the setting of `--search voxel-planes` and the bench.
  std::size_t auto_plane_points = 5000;
  /// [-], > 0: kVoxelPlanes' finest cell in voxels (the reduction voxel, or diagonal / 500 when
  /// source_voxel_m = 0); 3 voxels hold about 9 points of a surface sampled once per voxel.
  double plane_cell_voxels = 3.0;
  std::size_t plane_min_points = 5;  ///< [points], >= 3: kVoxelPlanes' least points for a cell's plane
  std::size_t coarse_match_points = 1000;  ///< [points], >= 6: kVoxelPlanes' source points while far (see there)
  /// [levels], 1..8: kProjective's near phase runs coarse to fine over this many source levels, as
  /// KinectFusion's projective ICP (Newcombe et al. 2011 §3.5: 3 levels). Level l is every 4^l-th
  /// (reduced) source point, kept only while it holds coarse_match_points; the phase starts on the
  /// coarsest and moves one level finer each time a level settles (tolerances, cycle or χ² stop:
  /// a step within that level's noise); only the full level settles the run, and its last
  /// iteration gives inliers, overlap, RMSE and conditioning. IcpResult::iterations counts every
  /// level's iterations. 1: every near iteration on all points.
  std::size_t projective_levels = 3;
  /// [points], 0 or >= 6: the iterations use at most this many of the reduced source points
  /// (every n-th, in the reduction's deterministic order); 0 = all.
  std::size_t max_match_points = 0;
  /// After convergence (either metric, either search), the result is turned by ±90° about the
  /// dominant normal of its pairs, about their centroid (and about the target's centroid when one
  /// of those two came back to the result), and re-aligned from each on the target's voxel planes
  /// (1000 source points, 200 of them in the far phase, at most 30 iterations, stopped once settled to
  /// 1 mm / 0.06° per iteration): a box-shaped room also fits a quarter turn off. Each
  /// pose is scored by its fit share (IcpResult::fit_share). An alternative better by more than
  /// symmetry_margin replaces the result (ICP is run again from it); one within the margin makes the
  /// result kAmbiguous. Costs two to four short voxel-plane runs (and, with the kd-tree search, one pass to
  /// build the planes).
  bool symmetry_check = true;
  double symmetry_margin = 0.05;  ///< [-], [0, 1): fit-share difference that decides (see above)
  /// [-], (0, 1): kPlaneToPlane's covariance shape diag(ε, 1, 1) in each point's k-NN eigenbasis,
  /// ε across the surface (Segal et al. 2009 §III.B: ε = 1e-3, as fast_gicp and small_gicp).
  double gicp_epsilon = 1e-3;
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const IcpConfig& config);

enum class IcpStatus : std::uint8_t {
  kConverged,      ///< updates below tolerance, overlap and conditioning fine
  kMaxIterations,  ///< still moving after max_iterations
  kTooFewPoints,   ///< source or target has fewer than 6 valid points (or no target normals)
  kNoOverlap,      ///< fewer than min_overlap of the source found a partner within the limit
  kDegenerate,     ///< the matched geometry leaves a motion free (see degeneracy_ratio)
  kMisaligned,     ///< 1.4826 · median pair distance above max(min_correspondence_m, 2 voxels): surfaces apart
  kAmbiguous,      ///< converged, but a pose ±90° about the dominant normal fits as well (symmetry_check)
};
/// "converged", "max_iterations", "too_few_points", "no_overlap", "degenerate", "misaligned", "ambiguous".
std::string ToString(IcpStatus status);

struct IcpResult {
  Pose3 T_target_source;     ///< maps source points into the target frame
  bool converged = false;    ///< status == kConverged
  IcpStatus status = IcpStatus::kTooFewPoints;
  std::string reason;        ///< one line for a person when not converged
  /// Solves of the returned run: far phase, every level of kProjective's near phase (projective_levels)
  /// and the final phase together (not the symmetry check's probes).
  std::size_t iterations = 0;
  std::size_t source_points = 0;     ///< valid (reduced) source points matched each iteration
  std::size_t inliers = 0;           ///< pairs within the final limit
  double overlap = 0.0;              ///< inliers / source_points
  /// RMS of the inliers' distances (point to point) or residuals along the target normal (point
  /// to plane, plane to plane) [m]
  double rmse_m = 0.0;
  double final_limit_m = 0.0;        ///< the distance limit of the last iteration [m]
  double conditioning = 0.0;         ///< smallest / largest eigenvalue of the scaled normal matrix [-]
  /// symmetry_check: share of (up to 1000) source points within
  /// max(min_correspondence_m, 2 voxels) of a target voxel plane at the result, and at the best
  /// alternative minimum found ±90° away (the replaced result's when it was replaced); 0: not checked.
  double fit_share = 0.0;
  double alternative_fit_share = 0.0;
  /// The search that produced this result: kVoxelPlanes, kProjective or kKdTree (never kAuto);
  /// kKdTree for point to point and plane to plane, and for kProjective on a target it refused.
  IcpTargetSearch target_search = IcpTargetSearch::kKdTree;
};

/// Aligns `source` to `target` starting from `initial` (T_target_source). Invalid (NaN) points
/// are ignored; organization is ignored except by IcpTargetSearch::kProjective (the target's).
IcpResult AlignIcp(const PointCloud& source, const PointCloud& target, const Pose3& initial = {},
                   const IcpConfig& config = {});

}  // namespace facet::registration
