#pragma once
/// \file Loop closure for 2D mapping (beyond seed 001, whose incremental method fails in cyclic
/// environments, §2.2): key scans are matched against submaps built from key scans placed much
/// earlier along the trajectory, each match is verified before it is trusted, and the SE(2)
/// poses are refined by the registration module's Ceres pose graph (planar poses as SE(3) with
/// z = 0, rotation about +z; every edge is planar, so the solution stays planar).
///
/// A candidate pair (j earlier, i later): both key scans, path travelled between them ≥
/// min_travel_m, estimated positions ≤ max_distance_m apart (j: the nearest such key scan).
/// The submap: the key scans at least min_travel_m / 2 back whose estimates are nearest to i's
/// (at most submap_scans, within submap_radius_m). Scan i's points within reach of the submap's
/// coarsest level at i's estimate are matched without a motion prior on its likelihood-field
/// pyramid, whose value outside the grid is 0 (a corridor scan whose ends the submap never saw
/// slid along the corridor when unseen space scored 1 or the whole scan was matched). Checks, in order, each counted when it rejects:
/// 1. score: mean field value ≥ min_score;
/// 2. overlap: share of all the scan's points within one fine cell of a submap obstacle (field value
///    ≥ 0.5) ≥ min_overlap;
/// 3. uniqueness (the second check): matches started start_offset_m away along x and y of the
///    robot frame and start_offset_rad turned each land within max_disagreement_m /
///    max_disagreement_rad of the first (a straight corridor, free along its axis, fails it);
///    3b. no rival optimum: matches started ambiguity_offset_m × 1..ambiguity_steps away along x
///    and y that land elsewhere (> start_offset_m away) must fit clearly worse: the mean of the
///    paired per-point field differences ≥ ambiguity_z standard errors (repeating doors or
///    pillars give a second optimum a door spacing away that fits as well);
/// 4. consistency with the odometry chain: the correction of i's current estimate is at most
///    max_correction_m + correction_per_m × travelled path (angle likewise);
/// 5. confirmation (loop_consistency.hpp): a closure is kept only once more of its neighbours —
///    kept or waiting closures whose both ends lie within confirm_within_m of path of its own —
///    agree with it than disagree (χ² of their disagreement ≤ consistency_chi2, the edge noise
///    below), at least one. Until then it waits; one never confirmed is counted in
///    rejected_unconfirmed. A closure that slid by a door spacing along a corridor
///    passed checks 1–4 on csail (four kept closures 2.5–4.2 m off); its neighbours disagree with it.
/// Accepted pairs become edges T_j_i next to the consecutive edges of the incremental poses;
/// the graph is re-optimized as soon as an accepted correction exceeds reoptimize_m (so later
/// candidates are searched on corrected poses) and once at the end.
///
/// Weights: a consecutive edge over a step of length d has σ = odometry_sigma_m · √d (a random
/// walk: σ per √m, so a densely sampled log is not looser per metre than a sparse one; d at least
/// min_step_m), a loop edge σ = odometry_sigma_m · sigma_scale / √loop_weight (LoopEdge). After every optimization the
/// loop edge with the largest whitened residual is dropped while that residual exceeds
/// max_residual (then re-optimized): a closure that slid along a corridor with repeating doors
/// passes the checks above, but the chain of consecutive edges cannot follow it.
#include <cstddef>
#include <string>
#include <vector>

#include "facet/core/pose.hpp"
#include "facet/scanmatch/likelihood_field.hpp"
#include "facet/scanmatch/loop_consistency.hpp"
#include "facet/scanmatch/scan_match.hpp"
#include "facet/scanmatch/scan_points.hpp"

namespace facet::scanmatch {

struct LoopClosureConfig {
  double key_scan_distance_m = 0.3;  ///< [m], > 0, travel between key scans (submap members)
  double try_every_m = 1.0;          ///< [m], >= 0, travel between closure attempts
  double min_travel_m = 8.0;         ///< [m], > 0, path between the pair's scans
  double max_distance_m = 2.0;       ///< [m], > 0, between the pair's estimated positions
  std::size_t submap_scans = 20;     ///< [-], >= 1, most key scans in a submap (the nearest to i's estimate)
  double submap_radius_m = 4.0;      ///< [m], > 0, submap key scans at most this far from i's estimate
  /// [m], > 0: submap points farther than this from i's estimate are left out (a smaller field
  /// to build). 10 m lost the far end walls that fix the position along a corridor: the
  /// simulated loop's seam error rose from 4.7 to 5.6 cm.
  double crop_m = 20.0;
  /// [m], >= 0: the submap must hold key scans this much path before and after j (j at the start
  /// of the run, or at a dead end, sees only one way: a corridor scan slid towards it).
  double min_coverage_m = 1.0;
  /// Finest level of the submap's pyramid: finer than the local map's (10 cm, 0.2 m), as a
  /// closing edge's error goes straight into the optimized poses.
  LikelihoodFieldConfig field{0.05, 0.1};
  int pyramid_levels = 5;            ///< [-], 1..8 (coarsest: 0.8 m cells)
  MatchConfig match;                 ///< the closing match (its prior sigmas are ignored: no prior)
  double min_score = 0.55;           ///< [-], [0, 1]
  double min_overlap = 0.6;          ///< [-], [0, 1]
  double start_offset_m = 0.25;      ///< [m], >= 0 (0: no uniqueness check)
  double start_offset_rad = 0.1;     ///< [rad], >= 0
  double max_disagreement_m = 0.05;  ///< [m], > 0
  double max_disagreement_rad = 0.02;  ///< [rad], > 0
  double max_correction_m = 0.3;       ///< [m], > 0
  double correction_per_m = 0.03;      ///< [m/m], >= 0
  double max_correction_rad = 0.15;    ///< [rad], > 0
  double correction_rad_per_m = 0.01;  ///< [rad/m], >= 0
  double reoptimize_m = 0.05;          ///< [m], >= 0
  /// [m/√m], > 0, σ of a consecutive edge's translation per √m of its length (the noisy-odometry
  /// matching's 1 m errors are 2.3–2.7 cm on the eight logs) ...
  double odometry_sigma_m = 0.025;
  double odometry_sigma_rad = 0.01;    ///< [rad/√m], > 0, ... and rotation
  double min_step_m = 0.05;            ///< [m], > 0, shortest step length in a consecutive edge's σ
  double max_residual = 3.0;           ///< [-], > 0, largest whitened residual of a kept loop edge
  double loop_weight = 1.0;            ///< [-], > 0, a loop edge's weight (σ / √weight)
  double huber_scale = 3.0;            ///< [-], >= 0, Huber loss on whitened edge residuals
  /// A loop edge's σ also holds its submap's own chain error: σ² = σ_loop² + σ_chain² · span / 2,
  /// σ_chain the consecutive edges' σ per √m, span the path covered by the submap's key scans
  /// (LoopEdge::sigma_scale). Off: every loop edge σ_loop.
  bool submap_chain_sigma = true;
  double ambiguity_offset_m = 1.0;  ///< [m], > 0, check 3b's start spacing (the coarsest level's cell: 0.8 m)
  int ambiguity_steps = 2;           ///< [-], 0..10, starts per direction (0: no check 3b)
  /// [-], >= 0, check 3b's margin in standard errors: 3.09, one-sided 99.9 % of a normal.
  double ambiguity_z = 3.09;
  /// [m], >= 0, check 5: closures confirm each other when both their earlier ends and both their
  /// later ends are at most this far apart along the path (0: no confirmation needed). 8 m: the
  /// chains of such a pair are σ ≈ 0.07 m and 0.03 rad long under the edge model above (two
  /// chains ≈ 0.2 m across), small against the metre-scale slides the check is for, and a
  /// revisit of a few metres gives several attempts (one per try_every_m).
  double confirm_within_m = 8.0;
  /// [-], > 0, check 5's gate on the squared Mahalanobis distance (3 dof) of two closures'
  /// disagreement: 16.27, the 99.9 % quantile of χ² with 3 degrees of freedom.
  double consistency_chi2 = 16.27;
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const LoopClosureConfig& config);

struct LoopEdge {
  std::size_t from = 0, to = 0;  ///< scan indices, from < to
  Pose2 T_from_to;
  /// [-], >= 1: the edge's σ over the loop edge's (odometry_sigma / √loop_weight):
  /// √(1 + span / (2 · 1 m)) when submap_chain_sigma, span the path its submap's key scans cover
  /// (the submap is itself a piece of chain; its scans' relative errors enter the closure).
  double sigma_scale = 1.0;
};

struct LoopClosureResult {
  std::vector<Pose2> poses;   ///< optimized world ← robot, one per scan
  std::vector<LoopEdge> closures;
  std::size_t attempts = 0;   ///< candidate pairs matched
  std::size_t rejected_coverage = 0;  ///< submap not around j, or too few query points near it
  std::size_t rejected_match = 0, rejected_score = 0, rejected_overlap = 0, rejected_unique = 0,
              rejected_correction = 0;
  std::size_t rejected_ambiguous = 0;  ///< check 3b: a rival optimum fits as well
  std::size_t rejected_unconfirmed = 0;  ///< passed checks 1–4, never confirmed (check 5)
  std::size_t rejected_residual = 0;  ///< accepted, then dropped by the optimized graph (max_residual)
  std::size_t optimizations = 0;
  bool converged = true;      ///< every optimization converged
  std::string reason;         ///< the last solver message when one did not
};

/// `poses`: the incremental world ← robot poses, one per scan (std::invalid_argument otherwise).
LoopClosureResult CloseLoops(const std::vector<ScanPoints>& scans, const std::vector<Pose2>& poses,
                             const LoopClosureConfig& config = {});

}  // namespace facet::scanmatch
