#include "facet/field/field_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace facet::field {

FieldSequenceResult RunFieldSequence(const std::function<PointCloud(std::size_t)>& frame,
                                     const std::vector<Pose3>& poses, const FieldPipelineConfig& config,
                                     const std::function<void(std::size_t, std::size_t)>& progress) {
  return RunFieldFrames([&frame](std::size_t i) { return FieldFrame{frame(i), std::nullopt, {}}; }, poses,
                        config, progress);
}

FieldSequenceResult RunFieldFrames(const std::function<FieldFrame(std::size_t)>& frame,
                                   const std::vector<Pose3>& poses, const FieldPipelineConfig& config,
                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  FieldPipeline pipeline(config);
  voxel::VoxelGrid truth_grid(config.grid);
  FieldSequenceResult out;
  out.frames = poses.size();
  out.truth = !poses.empty();
  std::ostringstream csv;
  csv << "frame,status,steering,obstacle_status,silhouette,separation_m,points_in_rectangle,truth_steering,"
         "truth_points_in_rectangle\n";
  double pose_error_sum2 = 0;
  std::size_t pose_errors = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    FieldFrame f = frame(i);
    const bool has_truth = HasSimulatorTruth(f.cloud);
    out.truth = out.truth && has_truth;
    FrameTruth t;
    if (has_truth) t = TruthOfFrame(f.cloud, poses[i], config);
    const FrameReport r = f.raw ? pipeline.ProcessRaw(*f.raw, f.camera, poses[i]) : pipeline.Process(f.cloud, poses[i]);
    out.total += r.times;
    if (r.icp) {
      ++out.icp_pairs;
      out.icp_bridged += *r.icp == registration::IcpStatus::kConverged ? 0 : 1;
    }
    if (config.poses == PoseSource::kIcp && r.status == FrameStatus::kOk && voxel::IsUsablePose(poses[i])) {
      const double e = (r.T_world_sensor.translation - poses[i].translation).norm();
      pose_error_sum2 += e * e;
      out.pose_max_m = std::max(out.pose_max_m, e);
      ++pose_errors;
    }
    const voxel::Steering s = r.decision.steering;
    ++out.decisions[static_cast<std::size_t>(s)];
    if (has_truth) {
      truth_grid.InsertWorld(t.plant_points_world);
      out.correct += s == t.steering ? 1 : 0;
      out.unsafe_straight += s == voxel::Steering::kStraight && t.plant_points_in_rectangle >= kSolidObstaclePixels;
    }
    csv << i << ',' << ToString(r.status) << ',' << voxel::ToString(s) << ',' << voxel::ToString(r.decision.status)
        << ',' << r.decision.silhouette << ',' << r.decision.separation_m << ',' << r.decision.points_in_rectangle
        << ',' << (has_truth ? voxel::ToString(t.steering) : "") << ',';
    if (has_truth) csv << t.plant_points_in_rectangle;
    csv << '\n';
    if (progress) progress(i + 1, poses.size());
  }
  out.decisions_csv = csv.str();
  if (pose_errors > 0) out.pose_rmse_m = std::sqrt(pose_error_sum2 / static_cast<double>(pose_errors));
  out.maps = pipeline.Maps();
  if (out.truth) {
    out.truth_maps = TruthCanopy(truth_grid, config);
    out.heights = CompareHeights(out.maps.columns, *out.truth_maps);
  }
  return out;
}

nlohmann::json FieldSequenceJson(const FieldSequenceResult& r, const FieldPipelineConfig& config) {
  const double n = static_cast<double>(std::max<std::size_t>(r.frames, 1));
  const auto count = [&r](voxel::Steering s) { return r.decisions[static_cast<std::size_t>(s)]; };
  nlohmann::json j = {{"frames", r.frames},
                      {"canopy_volume_m3", r.maps.columns.canopy_volume_m3},
                      {"decisions",
                       {{"left", count(voxel::Steering::kLeft)},
                        {"right", count(voxel::Steering::kRight)},
                        {"straight", count(voxel::Steering::kStraight)},
                        {"stop", count(voxel::Steering::kStop)}}},
                      {"time_ms_per_frame", r.total.Total() / n}};
  j["stage_ms_per_frame"] = {{"decode", r.total.decode_ms / n},
                             {"filter", r.total.filter_ms / n},
                             {"register", r.total.register_ms / n},
                             {"voxel", r.total.voxel_ms / n},
                             {"obstacle", r.total.obstacle_ms / n}};
  j["maps_ms"] = {{"morphology", r.maps.morphology_ms}, {"columns", r.maps.columns_ms}};
  j["voxel_m"] = config.grid.voxel_size_m;
  j["voxels"] = {{"mapped", r.maps.mapped_voxels},
                 {"after_morphology", r.maps.morphed_voxels},
                 {"plant", r.maps.columns.plant_voxel_count}};
  j["morphology_skipped"] = r.maps.morphology_skipped;
  j["poses"] = ToString(config.poses);
  if (config.poses == PoseSource::kIcp) {
    j["icp"] = {{"pairs", r.icp_pairs}, {"bridged", r.icp_bridged}};
    j["pose_error_m"] = {{"rmse", r.pose_rmse_m}, {"max", r.pose_max_m}};
  }
  if (r.truth && r.truth_maps && r.heights) {
    j["canopy_volume_truth_m3"] = r.truth_maps->canopy_volume_m3;
    j["decision_accuracy"] = static_cast<double>(r.correct) / n;
    j["unsafe_straight"] = r.unsafe_straight;
    j["height_error_voxels"] = {{"mean", r.heights->mean_abs_error_voxels},
                                {"p90", r.heights->p90_abs_error_voxels},
                                {"columns", r.heights->columns},
                                {"missed_fraction", r.heights->missed_fraction}};
  }
  return j;
}

}  // namespace facet::field
