// The stages of a sequence: frame-to-frame registration, chained, and the merged map.
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "facet/evaluation/trajectory_error.hpp"
#include "facet/io/trajectory.hpp"
#include "facet/registration/icp.hpp"
#include "run_context.hpp"

namespace facet::pipeline::detail {
namespace {

double RotationAngleDeg(const Eigen::Quaterniond& q) {
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())) * 180.0 / std::numbers::pi;
}

struct VoxelKey {
  std::int64_t x, y, z;
  bool operator==(const VoxelKey&) const = default;
};
struct VoxelHash {
  std::size_t operator()(const VoxelKey& k) const {
    return static_cast<std::size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
  }
};

}  // namespace

void RunRegistrationStage(RunContext& ctx, StageReport& report) {
  const std::size_t n = ctx.frame_clouds.size();
  std::vector<Pose3> T_first(n);  // T_first_i: frame i in the first frame's coordinates
  Pose3 motion;                   // the last relative motion: the next frame's initial guess
  std::size_t converged = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const registration::IcpResult r =
        registration::AlignIcp(ctx.frame_clouds[i], ctx.frame_clouds[i - 1], motion, ctx.config->sequence.icp);
    PairRegistration row{i, i - 1, registration::ToString(r.status), r.rmse_m, r.overlap, r.iterations, {}, {}};
    if (r.converged) {
      ++converged;
      motion = r.T_target_source;
    }
    // A failed pair keeps the previous motion (constant velocity): one bad pair bends the
    // trajectory less than an identity would.
    T_first[i] = T_first[i - 1] * motion;
    ctx.registrations.push_back(row);
    if (*ctx.progress) (*ctx.progress)("registration", i, n - 1);
  }
  std::vector<io::StampedPose> stamped;
  Trajectory estimated{"estimated", "#ff9f1c", {}};
  for (std::size_t i = 0; i < n; ++i) {
    stamped.push_back({static_cast<double>(i), T_first[i]});
    estimated.positions.push_back(T_first[i].translation);
  }
  WriteOutput(ctx, report, "trajectory.txt", io::EncodeTumTrajectory(stamped));
  ctx.trajectories.push_back(estimated);
  report.summary = {{"pairs", n - 1}, {"converged", converged}, {"method", ctx.config->sequence.icp.metric ==
                                                                               registration::IcpMetric::kPointToPlane
                                                                           ? "point-to-plane"
                                                                           : "point-to-point"}};
  // Ground truth: poses.txt beside the frames (the simulator's), one line per frame.
  const std::filesystem::path truth_file = ctx.input / "poses.txt";
  if (std::filesystem::exists(truth_file)) {
    const std::vector<io::StampedPose> truth = io::ReadTumTrajectory(truth_file);
    if (truth.size() == n) {
      const Pose3 first_inv = truth.front().pose.Inverse();
      Trajectory t{"ground truth", "#2ec4b6", {}};
      std::vector<io::StampedPose> truth_first;  // the truth in the first frame's coordinates, as the estimate
      for (std::size_t i = 0; i < n; ++i) {
        const Pose3 T = first_inv * truth[i].pose;
        t.positions.push_back(T.translation);
        truth_first.push_back({static_cast<double>(i), T});
        if (i > 0) {
          const Pose3 rel_truth = (first_inv * truth[i - 1].pose).Inverse() * T;
          const Pose3 rel_est = T_first[i - 1].Inverse() * T_first[i];
          const Pose3 err = rel_truth.Inverse() * rel_est;
          ctx.registrations[i - 1].translation_error_m = err.translation.norm();
          ctx.registrations[i - 1].rotation_error_deg = RotationAngleDeg(err.rotation);
        }
      }
      ctx.trajectories.push_back(t);
      const evaluation::TrajectoryError e =
          evaluation::EvaluateTrajectory(stamped, truth_first, evaluation::FramewiseErrorConfig());
      if (e.status == evaluation::TrajectoryErrorStatus::kOk) {
        report.summary["ate_rmse_m"] = e.ate_rmse_m;
        report.summary["ate_max_m"] = e.ate_max_m;
      }
    } else {
      report.summary["ground_truth_note"] = "poses.txt has " + std::to_string(truth.size()) + " poses for " +
                                            std::to_string(n) + " frames: not compared";
    }
  }
  nlohmann::json pairs = nlohmann::json::array();
  for (const PairRegistration& p : ctx.registrations) {
    nlohmann::json j = {{"source", p.source}, {"target", p.target}, {"status", p.status},
                        {"rmse_m", p.rmse_m}, {"overlap", p.overlap}, {"iterations", p.iterations}};
    if (p.translation_error_m) j["translation_error_m"] = *p.translation_error_m;
    if (p.rotation_error_deg) j["rotation_error_deg"] = *p.rotation_error_deg;
    pairs.push_back(j);
  }
  report.summary["pair_results"] = pairs;
  ctx.frame_poses = T_first;  // for the map stage
  if (converged < n - 1)
    report.message = std::to_string(n - 1 - converged) + " of " + std::to_string(n - 1) +
                     " pairs did not converge (their motion was carried over from the previous pair)";
}

void RunMapStage(RunContext& ctx, StageReport& report) {
  const double voxel = ctx.config->sequence.map_voxel_m;
  const std::string& truth_field = ctx.config->evaluation.truth_field;
  bool truth = true;
  for (const PointCloud& f : ctx.frame_clouds) truth = truth && f.FindExtra(truth_field) != nullptr;
  std::unordered_map<VoxelKey, std::size_t, VoxelHash> occupied;
  PointCloud map;
  std::vector<std::uint32_t> labels;
  std::size_t input_points = 0;
  for (std::size_t f = 0; f < ctx.frame_clouds.size(); ++f) {
    const PointCloud& cloud = ctx.frame_clouds[f];
    const ExtraField* field = truth ? cloud.FindExtra(truth_field) : nullptr;
    const Pose3& T = ctx.frame_poses[f];
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!cloud.IsValid(i)) continue;
      ++input_points;
      const Eigen::Vector3d p = T * cloud.points[i].cast<double>();
      const VoxelKey key{static_cast<std::int64_t>(std::floor(p.x() / voxel)),
                         static_cast<std::int64_t>(std::floor(p.y() / voxel)),
                         static_cast<std::int64_t>(std::floor(p.z() / voxel))};
      if (!occupied.emplace(key, map.points.size()).second) continue;
      map.points.push_back(p.cast<float>());
      if (field != nullptr) {
        const double v = field->values[i];
        labels.push_back(std::isfinite(v) && v > 0.0 ? static_cast<std::uint32_t>(v) : 0u);
      }
    }
  }
  map.width = static_cast<std::uint32_t>(map.points.size());
  map.height = 1;
  map.frame_id = "first_frame";
  ctx.cloud = std::move(map);
  if (truth) ctx.truth = std::move(labels);
  PointCloud written = ctx.cloud;
  if (ctx.truth) written.labels = *ctx.truth;
  WriteOutput(ctx, report, "map.pcd", io::EncodePcd(written));
  report.summary = {{"frames", ctx.frame_clouds.size()}, {"input_points", input_points},
                    {"map_points", ctx.cloud.size()}, {"voxel_m", voxel}};
  ctx.frame_clouds.clear();  // the map replaces them
  ctx.frame_clouds.shrink_to_fit();
}

}  // namespace facet::pipeline::detail
