// facet scanmatch: 2D poses of a CARMEN log by likelihood-field scan matching (seed 001 §2).
#include <chrono>
#include <cmath>
#include <sstream>

#include "cli_common.hpp"
#include "facet/io/carmen.hpp"
#include "facet/io/trajectory.hpp"
#include "facet/scanmatch/log_scans.hpp"
#include "facet/scanmatch/estimate.hpp"
#include "facet/scanmatch/mapping.hpp"
#include "facet/scanmatch/occupancy_grid.hpp"
#include "facet/sensor/odometry.hpp"

namespace facet::cli {
namespace {

struct ScanmatchOptions {
  std::string log, poses, map, odometry = "log", method = "lm";
  double odometry_noise = 1.0;
  std::uint64_t seed = 1;
  bool no_loop_closure = false, odometry_only = false, json = false, sub_cell = false, pose_is_laser = false;
  scanmatch::MappingConfig mapping;
  scanmatch::LoopClosureConfig loops;
  scanmatch::ScanPointsConfig points;
};

/// The motion prior of --odometry: the log's poses, none, or the log's increments corrupted by
/// sensor::SimulateOdometry's noise model scaled by --odometry-noise.
std::vector<Pose2> Prior(const ScanmatchOptions& o, const scanmatch::LogScans& scans) {
  if (o.odometry == "none") return {};
  if (o.odometry == "log") return scans.odometry;
  const sensor::OdometryNoiseConfig noise = sensor::Scaled(o.mapping.motion.odometry, o.odometry_noise);
  std::vector<Pose2> out;
  for (const auto& r : sensor::SimulateOdometry(scans.odometry, scans.times_s, noise, o.seed)) out.push_back(r.pose);
  return out;
}

/// The prior integrated alone from the first scan's pose (no matching).
std::vector<Pose2> DeadReckoning(const std::vector<Pose2>& prior, const Pose2& start, std::size_t n) {
  std::vector<Pose2> out(n, start);
  for (std::size_t i = 1; i < n && !prior.empty(); ++i) out[i] = out[i - 1] * (prior[i - 1].Inverse() * prior[i]);
  return out;
}

CommandOutput RunScanmatch(const ScanmatchOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (o.odometry != "log" && o.odometry != "none" && o.odometry != "noisy")
    throw UsageError("scanmatch: --odometry must be log, none or noisy, got '" + o.odometry + "'");
  if (o.method != "lm" && o.method != "gradient")
    throw UsageError("scanmatch: --method must be lm or gradient, got '" + o.method + "'");
  if (!(o.odometry_noise >= 0.0 && o.odometry_noise <= 100.0))
    throw UsageError("scanmatch: --odometry-noise must be in [0, 100], got " + Number(o.odometry_noise));
  if (o.odometry_only && o.odometry == "none") throw UsageError("scanmatch: --odometry-only needs --odometry log|noisy");
  RequireInputFile(o.log);
  io::CarmenLog log = io::ReadCarmenLog(o.log);
  // CARMEN's FLASER x y θ is the laser's pose: with --pose-is-laser the poses are estimated (and
  // compared) in that frame, the laser at its origin, instead of a frame robot_frontlaser_offset behind it.
  if (o.pose_is_laser)
    for (LaserScan2D& scan : log.scans) scan.laser_offset = Pose2();
  const scanmatch::LogScans scans = scanmatch::PrepareLogScans(log, o.points);
  if (scans.scans.empty()) throw UsageError(o.log + ": no laser scans");
  scanmatch::MappingConfig mapping = o.mapping;
  if (o.sub_cell) mapping.field.sub_cell = true;
  mapping.match.method =
      o.method == "lm" ? scanmatch::MatchMethod::kLevenbergMarquardt : scanmatch::MatchMethod::kGradientAscent;
  if (o.method == "gradient") mapping.match.max_iterations = std::max(mapping.match.max_iterations, 100);
  // The motion prior's σ follow the noise model that --odometry noisy draws from, same scale.
  mapping.motion.odometry = sensor::Scaled(mapping.motion.odometry, o.odometry_noise);
  const std::vector<Pose2> prior = Prior(o, scans);
  const Pose2 origin = scans.robot_poses.front();
  const bool close_loops = !o.no_loop_closure && !o.odometry_only;
  scanmatch::EstimateResult estimate;
  if (o.odometry_only) {
    estimate.poses = DeadReckoning(prior, origin, scans.scans.size());
  } else {
    scanmatch::LoopClosureConfig loop_config = o.loops;
    if (o.sub_cell) loop_config.field.sub_cell = true;
    estimate = scanmatch::EstimatePoses(scans.scans, prior, origin, mapping, loop_config, close_loops);
  }
  const scanmatch::MappingResult& result = estimate.mapping;
  const scanmatch::LoopClosureResult& loops = estimate.loops;
  const double match_ms = MillisecondsSince(start);
  std::vector<io::StampedPose> poses;
  for (std::size_t i = 0; i < estimate.poses.size(); ++i)
    poses.push_back({scans.times_s[i], Pose3::FromPose2(estimate.poses[i])});
  io::WriteTumTrajectory(o.poses, poses);
  std::vector<std::string> files{o.poses};
  if (!o.map.empty()) {
    std::vector<scanmatch::WorldScan> world;
    for (std::size_t i = 0; i < scans.scans.size(); ++i) world.push_back(scanmatch::ToWorld(scans.scans[i], estimate.poses[i]));
    const scanmatch::OccupancyGrid grid = scanmatch::BuildOccupancyGrid(world);
    if (grid.status != scanmatch::GridStatus::kOk) throw std::runtime_error("scanmatch: the map is empty or too large");
    scanmatch::WriteOccupancyMap(o.map, grid);
    std::filesystem::path yaml = o.map, png = o.map;
    files.insert(files.end(), {o.map, yaml.replace_extension(".yaml").string(), png.replace_extension(".png").string()});
  }
  CommandOutput out;
  const std::size_t n = scans.scans.size();
  nlohmann::json closures = nlohmann::json::array();  // each accepted closure, for inspection
  for (const scanmatch::LoopEdge& e : loops.closures)
    closures.push_back({{"from", e.from}, {"to", e.to}, {"x", e.T_from_to.x}, {"y", e.T_from_to.y},
                        {"theta", e.T_from_to.theta}});
  out.json = {{"log", o.log},
              {"scans", n},
              {"odometry", o.odometry},
              {"odometry_noise", o.odometry_noise},
              {"seed", o.seed},
              {"method", o.method},
              {"odometry_only", o.odometry_only},
              {"pose_is_laser", o.pose_is_laser},
              {"loop_closure", close_loops},
              {"loop_closures", loops.closures.size()},
              {"loop_attempts", loops.attempts},
              {"loop_edges", closures},
              {"loop_rejected", {{"match", loops.rejected_match},
                                 {"score", loops.rejected_score},
                                 {"overlap", loops.rejected_overlap},
                                 {"unique", loops.rejected_unique},
                                 {"correction", loops.rejected_correction},
                                 {"ambiguous", loops.rejected_ambiguous},
                                 {"unconfirmed", loops.rejected_unconfirmed},
                                 {"residual", loops.rejected_residual}}},
              {"pose_graph_optimizations", loops.optimizations},
              {"pose_graph_converged", loops.converged},
              {"matched", result.matched},
              {"fallbacks", result.fallbacks},
              {"key_scans", result.key_scans},
              {"skipped_backwards", scans.skipped_backwards},
              {"empty_scans", scans.empty_scans},
              {"dropped_no_return", scans.dropped_no_return},
              {"dropped_invalid", scans.dropped_invalid},
              {"dropped_range", scans.dropped_range},
              {"match_ms_per_scan", match_ms / double(n)},
              {"files", files},
              {"time_ms", MillisecondsSince(start)}};
  std::ostringstream s;
  s << "scanmatch " << o.log << ": " << n << " scans, " << result.matched << " matched, " << result.fallbacks
    << " kept the prior (" << o.odometry << " odometry) -> " << o.poses;
  if (scans.skipped_backwards > 0) s << "\n  warning: " << scans.skipped_backwards << " scan(s) skipped: time went backwards";
  if (scans.empty_scans > 0) s << "\n  warning: " << scans.empty_scans << " scan(s) without usable readings";
  if (scans.dropped_invalid > 0) s << "\n  warning: " << scans.dropped_invalid << " NaN/non-positive reading(s) dropped";
  if (close_loops)
    s << "\n  loop closure: " << loops.closures.size() << " of " << loops.attempts << " candidate(s) accepted, "
      << loops.optimizations << " pose-graph optimization(s)";
  if (!loops.converged) s << "\n  warning: the pose graph did not converge: " << loops.reason;
  out.summary = s.str();
  return out;
}

}  // namespace

void RegisterScanmatch(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("scanmatch", "2D poses of a CARMEN log by likelihood-field scan matching");
  auto o = std::make_shared<ScanmatchOptions>();
  const scanmatch::MappingConfig d;
  sub->add_option("log", o->log, "CARMEN log (plain or .gz)")->required();
  sub->add_option("-o,--output", o->poses, "poses, TUM format, one line per scan (ipc time stamp)")->required();
  sub->add_option("--map", o->map, "occupancy grid MAP.pgm (+ MAP.yaml, MAP.png; ROS map_server)");
  sub->add_option("--odometry", o->odometry, "motion prior: log | none | noisy (default log)");
  sub->add_option("--odometry-noise", o->odometry_noise,
                  "scale of the odometry noise model (1 = per step σ " + Number(d.motion.odometry.translation_sigma_m_per_sqrt_m) +
                      " m/√m, " + Number(d.motion.odometry.rotation_sigma_rad_per_sqrt_m) + " rad/√m, " +
                      Number(d.motion.odometry.rotation_sigma_rad_per_sqrt_rad) +
                      " rad/√rad: variance ∝ distance and turn): noisy draws from it, and the motion prior's weight "
                      "follows it (default 1)");
  sub->add_option("--seed", o->seed, "seed of the noisy odometry (default 1)");
  sub->add_option("--method", o->method, "lm (Levenberg–Marquardt, default) | gradient (seed 001 eq. 1)");
  sub->add_option("--resolution", o->mapping.field.resolution_m,
                  "finest likelihood-field cell [m] (default " + Number(d.field.resolution_m) + ")");
  sub->add_option("--levels", o->mapping.pyramid_levels, "pyramid levels (default " + Number(d.pyramid_levels) + ")");
  sub->add_flag("--sub-cell", o->sub_cell,
                "sub-cell likelihood field (point-to-line distances; docs/scanmatch.md) for the local map and the "
                "loop-closure submaps");
  sub->add_flag("--pose-is-laser", o->pose_is_laser,
                "take the log's scan poses as the laser's pose (laser offset 0), as CARMEN's FLASER convention has "
                "it; default: the robot's, the laser robot_frontlaser_offset ahead (docs/scanmatch.md)");
  sub->add_flag("--odometry-only", o->odometry_only, "no matching: the prior integrated alone (a baseline)");
  const scanmatch::LoopClosureConfig lc;
  sub->add_flag("--no-loop-closure", o->no_loop_closure, "incremental poses only (no loop closure, no pose graph)");
  sub->add_option("--loop-min-travel", o->loops.min_travel_m,
                  "loop closure: least path between a closing pair [m] (default " + Number(lc.min_travel_m) + ")");
  sub->add_option("--loop-max-distance", o->loops.max_distance_m,
                  "loop closure: most distance between a pair's estimates [m] (default " + Number(lc.max_distance_m) + ")");
  sub->add_option("--loop-weight", o->loops.loop_weight,
                  "loop closure: a loop edge's weight against a 1 m chain segment (default " + Number(lc.loop_weight) + ")");
  sub->add_option("--loop-max-residual", o->loops.max_residual,
                  "loop closure: loop edges whose whitened residual in the optimized graph exceeds this are dropped "
                  "(default " + Number(lc.max_residual) + ")");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() -> CommandOutput { return RunScanmatch(*o); }; });
}

}  // namespace facet::cli
