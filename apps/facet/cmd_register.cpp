// facet register SOURCE TARGET: rigid alignment of two scans by ICP (point to point with Horn's
// method, or point to plane) or, for range-camera frames, by amplitude-image features (seed 004);
// prints T_target_source and whether it can be trusted.
#include <cmath>
#include <sstream>

#include "cli_common.hpp"
#include "facet/io/cloud_io.hpp"
#include "feature_method.hpp"
#include "facet/registration/icp.hpp"

namespace facet::cli {
namespace {

struct RegisterOptions {
  std::string source, target;
  std::string method = "point-to-plane";
  std::string init;
  std::string search = "projective";
  std::optional<double> max_distance, voxel;
  std::optional<std::size_t> max_iterations;
  FeatureOptions features;
  bool json = false;
};

// "tx ty tz qx qy qz qw" (the quaternion is normalised; it must not be zero).
Pose3 ParseInit(const std::string& text) {
  std::istringstream in(text);
  double v[7];
  for (double& x : v)
    if (!(in >> x) || !std::isfinite(x))
      throw UsageError("register: --init wants 7 numbers \"tx ty tz qx qy qz qw\", got '" + text + "'");
  std::string rest;
  if (in >> rest) throw UsageError("register: --init wants 7 numbers, got more: '" + text + "'");
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!(q.norm() > 1e-9)) throw UsageError("register: --init quaternion is zero");
  return Pose3(q.normalized(), Eigen::Vector3d(v[0], v[1], v[2]));
}

nlohmann::json PoseJson(const Pose3& T) {
  const Eigen::Vector3d& t = T.translation;
  const Eigen::Quaterniond& q = T.rotation;
  return {{"translation", {t.x(), t.y(), t.z()}}, {"quaternion", {q.x(), q.y(), q.z(), q.w()}}};  // x y z w
}

std::string PoseLine(const Pose3& T) {
  const Eigen::Vector3d& t = T.translation;
  const Eigen::Quaterniond& q = T.rotation;
  std::ostringstream s;
  s << "T_target_source: t = (" << t.x() << ", " << t.y() << ", " << t.z() << ") m, q = (" << q.x() << ", " << q.y()
    << ", " << q.z() << ", " << q.w() << ")\n";
  return s.str();
}

CommandOutput RunFeatureRegister(const RegisterOptions& o, const registration::IcpConfig& icp, const Pose3& initial,
                                 const PointCloud& source, const PointCloud& target) {
  const registration::FeatureOdometryConfig config = FeatureConfigFrom("register", o.features, icp);
  const auto start = std::chrono::steady_clock::now();
  const registration::FeatureResult r = registration::AlignFeatures(source, target, initial, config);
  const double time_ms = MillisecondsSince(start);
  CommandOutput out;
  out.json = PoseJson(r.T_target_source);
  out.json.update(FeatureJson(r));
  out.json["converged"] = r.converged;
  out.json["method"] = "features";
  out.json["detector"] = registration::ToString(config.detector);
  out.json["time_ms"] = time_ms;
  std::ostringstream s;
  s << PoseLine(r.T_target_source) << "  " << registration::ToString(r.status)
    << (r.reason.empty() ? "" : ": " + r.reason) << "\n  " << r.inliers << " of " << r.matches_3d << " "
    << registration::ToString(config.detector) << " matches agree, rmse " << r.rmse_m << " m"
    << (r.refined ? ", refined by ICP" : "") << ", " << time_ms << " ms";
  out.summary = s.str();
  return out;
}

CommandOutput RunRegister(const RegisterOptions& o) {
  registration::IcpConfig config;
  const RegistrationMethod method = RegistrationMethodOption("register", o.method);
  config.metric = method.metric;
  if (o.max_distance) {
    config.max_correspondence_m = *o.max_distance;
    config.min_correspondence_m = std::min(config.min_correspondence_m, *o.max_distance);
  }
  if (o.voxel) config.source_voxel_m = *o.voxel;
  if (o.max_iterations) config.max_iterations = *o.max_iterations;
  ApplyIcpSearchOption("register", o.search, config);
  const Pose3 initial = o.init.empty() ? Pose3() : ParseInit(o.init);
  RequireInputFile(o.source);
  RequireInputFile(o.target);
  const PointCloud source = io::ReadCloud(o.source);
  const PointCloud target = io::ReadCloud(o.target);
  if (method.features) return RunFeatureRegister(o, config, initial, source, target);
  const auto start = std::chrono::steady_clock::now();
  const registration::IcpResult r = registration::AlignIcp(source, target, initial, config);
  const double time_ms = MillisecondsSince(start);
  CommandOutput out;
  out.json = PoseJson(r.T_target_source);
  out.json.update({{"converged", r.converged},
                   {"status", registration::ToString(r.status)},
                   {"reason", r.reason},
                   {"rmse", r.rmse_m},
                   {"inliers", r.inliers},
                   {"source_points", r.source_points},
                   {"overlap", r.overlap},
                   {"conditioning", r.conditioning},
                   {"iterations", r.iterations},
                   {"final_limit_m", r.final_limit_m},
                   {"fit_share", r.fit_share},
                   {"alternative_fit_share", r.alternative_fit_share},
                   {"target_search", IcpSearchName(r.target_search)},
                   {"time_ms", time_ms}});
  std::ostringstream s;
  s << PoseLine(r.T_target_source) << "  " << registration::ToString(r.status)
    << (r.reason.empty() ? "" : ": " + r.reason) << "\n  rmse " << r.rmse_m << " m, " << r.inliers << " of "
    << r.source_points << " source points matched, " << r.iterations << " iterations, " << time_ms << " ms";
  out.summary = s.str();
  return out;
}

}  // namespace

void RegisterRegister(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("register", "rigid alignment of SOURCE onto TARGET by ICP or image features");
  auto o = std::make_shared<RegisterOptions>();
  const registration::IcpConfig defaults;
  sub->add_option("SOURCE", o->source, "the scan to move")->required();
  sub->add_option("TARGET", o->target, "the scan it is aligned to")->required();
  sub->add_option("--method", o->method,
                  "icp (point to point, Horn's quaternion method), point-to-plane (default), gicp (generalized ICP: "
                  "plane to plane, Segal et al. 2009) or features "
                  "(range-camera frames: keypoints on the amplitude image, RANSAC, Horn; seed 004)");
  sub->add_option("--init", o->init, "initial T_target_source \"tx ty tz qx qy qz qw\" (default identity)");
  sub->add_option("--max-distance", o->max_distance,
                  "first correspondence limit [m] (default " + Number(defaults.max_correspondence_m) +
                      "; it then adapts to the residuals)");
  sub->add_option("--voxel", o->voxel, "reduce source and target to one point per voxel of this size [m]; 0 keeps every point (default: bounding-box diagonal / 500, grown until the source has at most " + std::to_string(defaults.max_source_points) + " points)");
  sub->add_option("--max-iterations", o->max_iterations,
                  "iteration limit (default " + std::to_string(defaults.max_iterations) + ")");
  sub->add_option("--search", o->search, kIcpSearchHelp);
  AddFeatureOptions(*sub, o->features);
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() { return RunRegister(*o); }; });
}

}  // namespace facet::cli
