#include "facet/scanmatch/loop_closure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"
#include "facet/registration/pose_graph.hpp"
#include "facet/scanmatch/mapping.hpp"

namespace facet::scanmatch {

void Validate(const LoopClosureConfig& c) {
  const char* n = "LoopClosureConfig";
  Validate(c.field);
  Validate(c.match);
  RequireConfig(n, c.key_scan_distance_m > 0.0, "key_scan_distance_m", c.key_scan_distance_m, "> 0");
  RequireConfig(n, c.try_every_m >= 0.0, "try_every_m", c.try_every_m, ">= 0");
  RequireConfig(n, c.min_travel_m > 0.0, "min_travel_m", c.min_travel_m, "> 0");
  RequireConfig(n, c.max_distance_m > 0.0, "max_distance_m", c.max_distance_m, "> 0");
  RequireConfig(n, c.submap_scans >= 1, "submap_scans", double(c.submap_scans), ">= 1");
  RequireConfig(n, c.crop_m > 0.0, "crop_m", c.crop_m, "> 0");
  RequireConfig(n, c.min_coverage_m >= 0.0, "min_coverage_m", c.min_coverage_m, ">= 0");
  RequireConfig(n, c.submap_radius_m > 0.0, "submap_radius_m", c.submap_radius_m, "> 0");
  RequireConfig(n, c.pyramid_levels >= 1 && c.pyramid_levels <= 8, "pyramid_levels", c.pyramid_levels, "in 1..8");
  RequireConfig(n, c.min_score >= 0.0 && c.min_score <= 1.0, "min_score", c.min_score, "in [0, 1]");
  RequireConfig(n, c.min_overlap >= 0.0 && c.min_overlap <= 1.0, "min_overlap", c.min_overlap, "in [0, 1]");
  RequireConfig(n, c.start_offset_m >= 0.0, "start_offset_m", c.start_offset_m, ">= 0");
  RequireConfig(n, c.start_offset_rad >= 0.0, "start_offset_rad", c.start_offset_rad, ">= 0");
  RequireConfig(n, c.max_disagreement_m > 0.0, "max_disagreement_m", c.max_disagreement_m, "> 0");
  RequireConfig(n, c.max_disagreement_rad > 0.0, "max_disagreement_rad", c.max_disagreement_rad, "> 0");
  RequireConfig(n, c.max_correction_m > 0.0, "max_correction_m", c.max_correction_m, "> 0");
  RequireConfig(n, c.correction_per_m >= 0.0, "correction_per_m", c.correction_per_m, ">= 0");
  RequireConfig(n, c.max_correction_rad > 0.0, "max_correction_rad", c.max_correction_rad, "> 0");
  RequireConfig(n, c.correction_rad_per_m >= 0.0, "correction_rad_per_m", c.correction_rad_per_m, ">= 0");
  RequireConfig(n, c.reoptimize_m >= 0.0, "reoptimize_m", c.reoptimize_m, ">= 0");
  RequireConfig(n, c.odometry_sigma_m > 0.0, "odometry_sigma_m", c.odometry_sigma_m, "> 0");
  RequireConfig(n, c.odometry_sigma_rad > 0.0, "odometry_sigma_rad", c.odometry_sigma_rad, "> 0");
  RequireConfig(n, c.min_step_m > 0.0, "min_step_m", c.min_step_m, "> 0");
  RequireConfig(n, c.max_residual > 0.0, "max_residual", c.max_residual, "> 0");
  RequireConfig(n, c.loop_weight > 0.0, "loop_weight", c.loop_weight, "> 0");
  RequireConfig(n, c.huber_scale >= 0.0, "huber_scale", c.huber_scale, ">= 0");
  RequireConfig(n, c.ambiguity_offset_m > 0.0, "ambiguity_offset_m", c.ambiguity_offset_m, "> 0");
  RequireConfig(n, c.ambiguity_steps >= 0 && c.ambiguity_steps <= 10, "ambiguity_steps", c.ambiguity_steps, "in 0..10");
  RequireConfig(n, c.ambiguity_z >= 0.0, "ambiguity_z", c.ambiguity_z, ">= 0");
  RequireConfig(n, c.confirm_within_m >= 0.0, "confirm_within_m", c.confirm_within_m, ">= 0");
  RequireConfig(n, c.consistency_chi2 > 0.0, "consistency_chi2", c.consistency_chi2, "> 0");
}

namespace {

double Separation(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

/// The planar pose of a Pose3 whose rotation is about +z.
Pose2 PlanarOf(const Pose3& p) {
  const Eigen::Vector3d x = p.rotation * Eigen::Vector3d::UnitX();
  return Pose2(p.translation.x(), p.translation.y(), std::atan2(x.y(), x.x()));
}

/// Pose graph over every scan: consecutive edges from the incremental poses, and the closures.
class LoopGraph {
 public:
  LoopGraph(const std::vector<Pose2>& incremental, const LoopClosureConfig& c) : config_(c) {
    graph_.translation_sigma_m = c.odometry_sigma_m;
    graph_.rotation_sigma_rad = c.odometry_sigma_rad;
    graph_.huber_scale = c.huber_scale;
    for (std::size_t k = 0; k + 1 < incremental.size(); ++k) {
      const Pose2 step = incremental[k].Inverse() * incremental[k + 1];
      // σ ∝ √d: weight 1/d (σ / √weight).
      const double d = std::max(std::hypot(step.x, step.y), c.min_step_m);
      edges_.push_back({k, k + 1, Pose3::FromPose2(step), 1.0 / d});
    }
    consecutive_ = edges_.size();
  }
  void Add(const LoopEdge& e) {
    edges_.push_back({e.from, e.to, Pose3::FromPose2(e.T_from_to), config_.loop_weight / (e.sigma_scale * e.sigma_scale)});
    loops_.push_back(e);
  }
  const std::vector<LoopEdge>& loops() const { return loops_; }
  /// Optimizes `poses` in place; then drops the worst loop edge while its whitened residual
  /// exceeds max_residual, re-optimizing after each.
  void Optimize(std::vector<Pose2>& poses, LoopClosureResult& result) {
    const std::vector<Pose2> start = poses;
    for (;;) {
      Solve(start, poses, result);
      std::size_t worst = 0;
      double worst_r = 0.0;
      for (std::size_t k = 0; k < loops_.size(); ++k) {
        const double r = Residual(loops_[k], poses);
        if (r > worst_r) {
          worst_r = r;
          worst = k;
        }
      }
      if (worst_r <= config_.max_residual) return;
      loops_.erase(loops_.begin() + std::ptrdiff_t(worst));
      edges_.erase(edges_.begin() + std::ptrdiff_t(consecutive_ + worst));
      ++result.rejected_residual;
    }
  }

 private:
  /// Whitened residual norm of loop edge e at `poses` (translation and rotation parts together).
  double Residual(const LoopEdge& e, const std::vector<Pose2>& poses) const {
    const Pose2 err = e.T_from_to.Inverse() * (poses[e.from].Inverse() * poses[e.to]);
    const double s = e.sigma_scale / std::sqrt(config_.loop_weight);
    return std::hypot(std::hypot(err.x, err.y) / (config_.odometry_sigma_m * s),
                      err.theta / (config_.odometry_sigma_rad * s));
  }
  void Solve(const std::vector<Pose2>& start, std::vector<Pose2>& poses, LoopClosureResult& result) const {
    std::vector<Pose3> initial;
    initial.reserve(start.size());
    for (const Pose2& p : start) initial.push_back(Pose3::FromPose2(p));
    const registration::PoseGraphResult r = registration::OptimizePoseGraph(initial, edges_, graph_);
    ++result.optimizations;
    if (r.status == registration::PoseGraphStatus::kInvalidInput)
      throw std::logic_error("CloseLoops: pose graph refused its edges: " + r.reason);
    if (r.status != registration::PoseGraphStatus::kConverged) {
      result.converged = false;
      result.reason = r.reason;
    }
    for (std::size_t i = 0; i < poses.size(); ++i) poses[i] = PlanarOf(r.poses[i]);
  }

  const LoopClosureConfig& config_;
  registration::PoseGraphConfig graph_;
  std::vector<registration::PoseGraphEdge> edges_;  // consecutive ones first, then loops_ in order
  std::size_t consecutive_ = 0;
  std::vector<LoopEdge> loops_;
};

/// Share of the points whose field value is at least 0.5 at T.
double NearShare(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& pts, const Pose2& T) {
  std::size_t near = 0;
  for (const auto& p : pts) near += field.Value(T * p) >= 0.5 ? 1 : 0;
  return pts.empty() ? 0.0 : double(near) / double(pts.size());
}

/// Matches started around `match` land back on it (checks 3 of the header).
bool LandsBack(const FieldPyramid& pyramid, const std::vector<Eigen::Vector2d>& pts, const Pose2& match,
            const LoopClosureConfig& c) {
  if (c.start_offset_m <= 0.0 && c.start_offset_rad <= 0.0) return true;
  const double d = c.start_offset_m, a = c.start_offset_rad;
  for (const Pose2& offset : {Pose2(d, 0, 0), Pose2(-d, 0, 0), Pose2(0, d, 0), Pose2(0, -d, 0), Pose2(0, 0, a),
                              Pose2(0, 0, -a)}) {
    const MatchResult m = MatchScan(pyramid, pts, match * offset, c.match);
    if (!m.ok()) return false;
    const Pose2 diff = match.Inverse() * m.T_world_robot;
    if (std::hypot(diff.x, diff.y) > c.max_disagreement_m || std::abs(diff.theta) > c.max_disagreement_rad) return false;
  }
  return true;
}

/// Check 5 of the header for a closure that passed checks 1–4: the closures to add now — `edge`
/// and the waiting ones that agree with it — if more of the kept and waiting closures near it
/// along the path agree with it than disagree (at least one); else none, and `edge` waits. Waiting closures too far back to be confirmed
/// by `edge` or any later one are dropped (counted in `expired`).
std::vector<LoopEdge> Confirm(const LoopEdge& edge, std::vector<LoopEdge>& waiting, const std::vector<LoopEdge>& kept,
                              const std::vector<Pose2>& poses, const std::vector<double>& travel,
                              const EdgeNoise& noise, const LoopClosureConfig& c, std::size_t& expired) {
  const double w = c.confirm_within_m;
  if (w <= 0.0) return {edge};
  const std::size_t before = waiting.size();
  std::erase_if(waiting, [&](const LoopEdge& e) { return travel[edge.to] - travel[e.to] > w; });
  expired += before - waiting.size();
  // +1: a neighbour that agrees, -1: one that disagrees, 0: not a neighbour.
  auto vote = [&](const LoopEdge& e) {
    if (std::abs(travel[e.from] - travel[edge.from]) > w || std::abs(travel[e.to] - travel[edge.to]) > w) return 0;
    return PairDisagreementChi2({e.from, e.to, e.T_from_to, e.sigma_scale}, {edge.from, edge.to, edge.T_from_to, edge.sigma_scale}, poses, travel,
                                noise) <= c.consistency_chi2
               ? 1
               : -1;
  };
  int agree = 0, disagree = 0;
  std::vector<int> waiting_votes;
  for (const LoopEdge& e : waiting) waiting_votes.push_back(vote(e));
  for (const LoopEdge& e : kept) waiting_votes.push_back(vote(e));
  for (const int v : waiting_votes) (v > 0 ? agree : disagree) += v != 0 ? 1 : 0;
  if (agree <= disagree) {  // no neighbour agrees, or as many disagree: wait
    waiting.push_back(edge);
    return {};
  }
  std::vector<LoopEdge> add;
  std::vector<LoopEdge> still;
  for (std::size_t k = 0; k < waiting.size(); ++k) (waiting_votes[k] > 0 ? add : still).push_back(waiting[k]);
  waiting = std::move(still);
  add.push_back(edge);
  return add;
}

/// Check 3b of the header: no distinct optimum reached from starts `ambiguity_offset_m` × 1..steps
/// away along the robot's x and y axes fits the query as well as `match` does. "As well": the
/// paired per-point field values (finest level) of `match` minus the other's have a mean below
/// ambiguity_z standard errors (points taken as independent, so the test is lenient).
bool NoRivalOptimum(const FieldPyramid& pyramid, const std::vector<Eigen::Vector2d>& pts, const Pose2& match,
                    const LoopClosureConfig& c) {
  const LikelihoodField& fine = pyramid.levels.front();
  for (int k = 1; k <= c.ambiguity_steps; ++k) {
    const double d = c.ambiguity_offset_m * k;
    for (const Pose2& offset : {Pose2(d, 0, 0), Pose2(-d, 0, 0), Pose2(0, d, 0), Pose2(0, -d, 0)}) {
      const MatchResult m = MatchScan(pyramid, pts, match * offset, c.match);
      if (!m.ok()) continue;
      const Pose2 diff = match.Inverse() * m.T_world_robot;
      if (std::hypot(diff.x, diff.y) <= c.start_offset_m) continue;  // back on the match: no rival
      double sum = 0.0, sum2 = 0.0;
      for (const auto& p : pts) {
        const double e = fine.Value(match * p) - fine.Value(m.T_world_robot * p);
        sum += e;
        sum2 += e * e;
      }
      const double n = double(pts.size()), mean = sum / n;
      const double se = std::sqrt(std::max(sum2 / n - mean * mean, 0.0) / n);
      if (mean < c.ambiguity_z * se) return false;
    }
  }
  return true;
}

}  // namespace

LoopClosureResult CloseLoops(const std::vector<ScanPoints>& scans, const std::vector<Pose2>& poses,
                             const LoopClosureConfig& config) {
  Validate(config);
  if (poses.size() != scans.size())
    throw std::invalid_argument("CloseLoops: " + std::to_string(poses.size()) + " poses for " +
                                std::to_string(scans.size()) + " scans");
  LoopClosureResult result;
  result.poses = poses;
  LoopGraph graph(poses, config);
  MatchConfig match = config.match;
  match.prior_sigma_m = match.prior_sigma_rad = 0.0;
  LikelihoodFieldConfig field = config.field;
  field.outside_value = 0.0;  // points slid off the submap gain nothing
  LoopClosureConfig checks = config;
  checks.match = match;
  // Path length at each scan (of the incremental poses: it does not change with corrections).
  std::vector<double> travel(scans.size(), 0.0);
  for (std::size_t i = 1; i < scans.size(); ++i) travel[i] = travel[i - 1] + Separation(poses[i - 1], poses[i]);
  std::vector<std::size_t> keys;  // key scans, in order
  double last_try = -1e300;
  bool pending = false;  // accepted edges not yet optimized
  std::vector<LoopEdge> waiting;  // passed checks 1–4, not yet confirmed (check 5)
  std::size_t expired = 0;
  const double loop_sigma = 1.0 / std::sqrt(config.loop_weight);
  const EdgeNoise noise{config.odometry_sigma_m, config.odometry_sigma_rad, config.min_step_m,
                        config.odometry_sigma_m * loop_sigma, config.odometry_sigma_rad * loop_sigma};
  for (std::size_t i = 0; i < scans.size(); ++i) {
    if (scans[i].points_robot.empty()) continue;
    if (!keys.empty() && travel[i] - travel[keys.back()] < config.key_scan_distance_m) continue;
    keys.push_back(i);
    if (travel[i] - last_try < config.try_every_m) continue;
    // Candidate j: the nearest earlier key scan at least min_travel_m back along the path.
    const Pose2& Ti = result.poses[i];
    std::size_t best = keys.size();
    double best_d = config.max_distance_m;
    for (std::size_t k = 0; k + 1 < keys.size() && travel[i] - travel[keys[k]] >= config.min_travel_m; ++k) {
      const double d = Separation(Ti, result.poses[keys[k]]);
      if (d <= best_d) {
        best_d = d;
        best = k;
      }
    }
    if (best == keys.size()) continue;
    last_try = travel[i];
    ++result.attempts;
    const std::size_t j = keys[best];
    // Submap: the submap_scans eligible key scans nearest to i's estimate, within submap_radius_m.
    std::vector<std::pair<double, std::size_t>> near;
    for (std::size_t k = 0; k + 1 < keys.size() && travel[i] - travel[keys[k]] >= 0.5 * config.min_travel_m; ++k) {
      const double d = Separation(Ti, result.poses[keys[k]]);
      if (d <= config.submap_radius_m) near.emplace_back(d, keys[k]);
    }
    std::sort(near.begin(), near.end());
    if (near.size() > config.submap_scans) near.resize(config.submap_scans);
    std::vector<WorldScan> submap;
    double first = travel[j], last = travel[j];
    for (const auto& [d, k] : near) {
      WorldScan w = ToWorld(scans[k], result.poses[k]);
      const Eigen::Vector2d centre(Ti.x, Ti.y);
      std::erase_if(w.points_world, [&](const Eigen::Vector2d& p) { return (p - centre).norm() > config.crop_m; });
      submap.push_back(std::move(w));
      first = std::min(first, travel[k]);
      last = std::max(last, travel[k]);
    }
    if (travel[j] - first < config.min_coverage_m || last - travel[j] < config.min_coverage_m) {
      ++result.rejected_coverage;
      continue;
    }
    const FieldPyramid pyramid = BuildFieldPyramid(submap, field, config.pyramid_levels);
    // The query: its points near submap structure at the estimate (the coarsest level's reach),
    // so that parts of the scan the submap never saw neither pull nor push.
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : scans[i].points_robot)
      if (pyramid.levels.back().Value(Ti * p) > 0.0) pts.push_back(p);
    if (pts.size() < 10) {
      ++result.rejected_coverage;
      continue;
    }
    const MatchResult m = MatchScan(pyramid, pts, Ti, match);
    if (!m.ok()) {
      ++result.rejected_match;
      continue;
    }
    if (m.score < config.min_score) {
      ++result.rejected_score;
      continue;
    }
    if (NearShare(pyramid.levels.front(), scans[i].points_robot, m.T_world_robot) < config.min_overlap) {
      ++result.rejected_overlap;
      continue;
    }
    if (!LandsBack(pyramid, pts, m.T_world_robot, checks)) {
      ++result.rejected_unique;
      continue;
    }
    if (!NoRivalOptimum(pyramid, pts, m.T_world_robot, checks)) {
      ++result.rejected_ambiguous;
      continue;
    }
    const Pose2 correction = Ti.Inverse() * m.T_world_robot;
    const double gap = travel[i] - travel[j];
    const double moved = std::hypot(correction.x, correction.y);
    if (moved > config.max_correction_m + config.correction_per_m * gap ||
        std::abs(correction.theta) > config.max_correction_rad + config.correction_rad_per_m * gap) {
      ++result.rejected_correction;
      continue;
    }
    // σ² = σ_loop² + σ_chain² · span / 2 with σ_loop = σ_chain · √(1 m): the submap spans travel [first, last].
    const double scale = config.submap_chain_sigma ? std::sqrt(1.0 + 0.5 * (last - first) / 1.0) : 1.0;
    const LoopEdge edge{j, i, result.poses[j].Inverse() * m.T_world_robot, scale};
    bool reoptimize = false;
    for (const LoopEdge& e : Confirm(edge, waiting, graph.loops(), result.poses, travel, noise, config, expired)) {
      graph.Add(e);
      pending = true;
      reoptimize = reoptimize || Separation(result.poses[e.from] * e.T_from_to, result.poses[e.to]) > config.reoptimize_m;
    }
    if (reoptimize) {
      graph.Optimize(result.poses, result);
      pending = false;
    }
  }
  result.rejected_unconfirmed = expired + waiting.size();
  if (pending) graph.Optimize(result.poses, result);
  result.closures = graph.loops();
  return result;
}

}  // namespace facet::scanmatch
