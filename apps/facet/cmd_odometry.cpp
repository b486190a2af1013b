// facet odometry DIR -o POSES.txt: frame-to-frame ICP or amplitude-image features (seed 004) over
// DIR's frames (*.pcd/*.ply/*.dat in name order), chained into T_world_camera poses written as
// TUM lines; with DIR/poses.txt (TUM, one line
// per frame, e.g. from `facet simulate`) the first pose is taken from it and the absolute
// trajectory error (ATE) is reported. --global adds loop closures and a pose graph over all frames.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_common.hpp"
#include "facet/evaluation/trajectory_error.hpp"
#include "facet/io/trajectory.hpp"
#include "facet/io/cloud_io.hpp"
#include "facet/registration/icp.hpp"
#include "facet/registration/loop_closure.hpp"
#include "facet/registration/pose_graph.hpp"
#include "feature_method.hpp"

namespace facet::cli {
namespace {

struct OdometryOptions {
  std::string dir, output;
  std::string method = "point-to-plane";
  std::string search = "projective";
  FeatureOptions features;
  bool global = false;
  bool json = false;
};

std::vector<std::filesystem::path> FramesIn(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw UsageError("odometry: " + dir + ": not a directory");
  std::vector<std::filesystem::path> frames;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".pcd" || ext == ".ply" || ext == ".dat")) frames.push_back(e.path());
  }
  std::sort(frames.begin(), frames.end());
  if (frames.size() < 2)
    throw UsageError("odometry: " + dir + " holds " + std::to_string(frames.size()) + " frame(s) (.pcd/.ply/.dat); needs 2 or more");
  return frames;
}

CommandOutput RunOdometry(const OdometryOptions& o) {
  registration::IcpConfig config;
  const RegistrationMethod method = RegistrationMethodOption("odometry", o.method);
  config.metric = method.metric;
  ApplyIcpSearchOption("odometry", o.search, config);
  const registration::FeatureOdometryConfig feature_config = FeatureConfigFrom("odometry", o.features, config);
  const std::vector<std::filesystem::path> frames = FramesIn(o.dir);
  std::vector<io::StampedPose> truth;
  const std::filesystem::path truth_path = std::filesystem::path(o.dir) / "poses.txt";
  if (std::filesystem::exists(truth_path)) {
    truth = io::ReadTumTrajectory(truth_path);
    if (truth.size() != frames.size())
      throw UsageError("odometry: " + truth_path.string() + " has " + std::to_string(truth.size()) + " poses for " +
                       std::to_string(frames.size()) + " frames");
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<Pose3> poses{truth.empty() ? Pose3() : truth[0].pose};
  nlohmann::json pairs = nlohmann::json::array();
  std::size_t failed = 0;
  // --global keeps every frame for the loop-closure search; otherwise two at a time.
  std::vector<PointCloud> kept;
  std::vector<registration::PoseGraphEdge> edges;
  PointCloud previous = io::ReadCloud(frames[0].string());
  if (o.global) kept.push_back(previous);
  Pose3 motion;  // T_{i-1,i} of the last pair: the next pair's start (constant velocity)
  registration::PoseWithCovariance chained{poses[0], registration::Matrix6d::Zero()};
  for (std::size_t i = 1; i < frames.size(); ++i) {
    PointCloud current = io::ReadCloud(frames[i].string());
    if (o.global) kept.push_back(current);
    nlohmann::json pair = {{"source", frames[i].filename().string()}, {"target", frames[i - 1].filename().string()}};
    bool converged = false;
    Pose3 estimate;
    registration::Matrix6d covariance = registration::Matrix6d::Zero();
    if (method.features) {
      const registration::FeatureResult r = registration::AlignFeatures(current, previous, motion, feature_config);
      converged = r.converged;
      estimate = r.T_target_source;
      covariance = r.covariance;
      pair.update(FeatureJson(r));
    } else {
      const registration::IcpResult r = registration::AlignIcp(current, previous, motion, config);
      converged = r.converged;
      estimate = r.T_target_source;
      pair.update({{"status", registration::ToString(r.status)}, {"reason", r.reason}, {"rmse", r.rmse_m},
                   {"iterations", r.iterations}, {"conditioning", r.conditioning}});
    }
    // A pair that did not converge (degenerate: a view of one wall) is bridged by the previous
    // motion rather than by its own pose, whose free direction is arbitrary.
    if (converged) motion = estimate;
    else ++failed;
    // Feature poses carry their fit's covariance along the chain (seed 004 fig. 7).
    chained = registration::Compose(chained, {motion, converged ? covariance : registration::Matrix6d::Zero()});
    poses.push_back(poses.back() * motion);
    edges.push_back({i - 1, i, motion, converged ? 1.0 : 0.01});
    pair["bridged"] = !converged;
    if (method.features)
      pair["chained_sigma_translation_m"] = std::sqrt(chained.covariance.topLeftCorner<3, 3>().trace());
    pairs.push_back(pair);
    previous = std::move(current);
  }
  nlohmann::json global;
  if (o.global) {
    registration::LoopClosureConfig lc;
    lc.icp = config;
    const std::vector<registration::PoseGraphEdge> closures = registration::FindLoopClosures(kept, poses, lc);
    edges.insert(edges.end(), closures.begin(), closures.end());
    const registration::PoseGraphResult g = registration::OptimizePoseGraph(poses, edges);
    global = {{"loop_closures", closures.size()}, {"status", registration::ToString(g.status)}, {"reason", g.reason},
              {"initial_cost", g.initial_cost}, {"final_cost", g.final_cost}};
    if (g.status == registration::PoseGraphStatus::kConverged) poses = g.poses;
  }
  const double time_ms = MillisecondsSince(start);
  std::vector<io::StampedPose> stamped;
  for (std::size_t i = 0; i < poses.size(); ++i) stamped.push_back({static_cast<double>(i), poses[i]});
  io::WriteTumTrajectory(o.output, stamped);
  CommandOutput out;
  out.json = {{"frames", frames.size()}, {"failed_pairs", failed}, {"output", o.output}, {"pairs", pairs},
              {"time_ms", time_ms}};
  if (o.global) out.json["global"] = global;
  if (method.features) {
    out.json["method"] = "features";
    out.json["detector"] = registration::ToString(feature_config.detector);
  }
  std::ostringstream s;
  s << "odometry over " << frames.size() << " frames: " << failed << " pair(s) not converged, " << time_ms
    << " ms; poses in " << o.output;
  if (o.global) s << "\n  pose graph: " << global["loop_closures"].get<std::size_t>() << " loop closures, " << global["status"].get<std::string>();
  if (!truth.empty()) {
    // The chain starts at the first true pose, so the estimate is in the truth's frame: no alignment.
    const evaluation::TrajectoryError e =
        evaluation::EvaluateTrajectory(stamped, truth, evaluation::FramewiseErrorConfig());
    if (e.status == evaluation::TrajectoryErrorStatus::kOk) {
      out.json["ate_rmse_m"] = e.ate_rmse_m;
      out.json["ate_max_m"] = e.ate_max_m;
      out.json["rotation_max_deg"] = e.rotation_max_deg;
      s << "\n  ATE against poses.txt: RMSE " << e.ate_rmse_m << " m, max " << e.ate_max_m << " m, rotation max "
        << e.rotation_max_deg << " deg";
    }
  }
  out.summary = s.str();
  return out;
}

}  // namespace

void RegisterOdometry(CLI::App& app, Action& action) {
  CLI::App* sub =
      app.add_subcommand("odometry", "chain frame-to-frame ICP or image-feature poses over a folder of frames into TUM poses");
  auto o = std::make_shared<OdometryOptions>();
  sub->add_option("DIR", o->dir, "folder of frames (.pcd/.ply/.dat, in name order); poses.txt there is used as ground truth")->required();
  sub->add_option("-o,--output", o->output, "TUM trajectory to write (t tx ty tz qx qy qz qw, T_world_camera)")->required();
  sub->add_option("--method", o->method,
                  "icp (point to point), point-to-plane (default), gicp (generalized ICP, plane to plane) or features "
                  "(range-camera frames: amplitude-image "
                  "keypoints, RANSAC, Horn; seed 004)");
  sub->add_option("--search", o->search, kIcpSearchHelp);
  AddFeatureOptions(*sub, o->features);
  sub->add_flag("--global", o->global,
                "then loop closures (ICP between non-consecutive frames whose poses are within " +
                    Number(registration::LoopClosureConfig{}.max_distance_m) + " m) and a pose graph (Ceres) over all frames");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() { return RunOdometry(*o); }; });
}

}  // namespace facet::cli
