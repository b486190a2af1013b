// facet planes IN: plane segmentation (seed 000 region growing, seed 001 grow-largest, seed 003
// RANSAC + ICP), planes as JSON, per-point labels as PCD.
#include <chrono>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/cloud_io.hpp"
#include "facet/io/label_image.hpp"
#include "facet/io/pcd.hpp"
#include "facet/segmentation/grow_largest.hpp"
#include "facet/segmentation/noise_estimation.hpp"
#include "facet/segmentation/ransac_icp.hpp"
#include "facet/segmentation/region_growing.hpp"

namespace facet::cli {

namespace {

struct PlanesOptions {
  std::string input;
  std::string method = "grow";
  std::optional<double> delta, epsilon, gamma;
  std::optional<std::size_t> theta;
  std::string noise = "none";
  std::uint64_t seed = 0;
  std::string labels_out;
  std::string image_out;
  std::string planes_out;
  bool json = false;
};

// The σ(r) model that --noise names, or nullopt for fixed thresholds. "auto" estimates it from
// the cloud (EstimateRangeNoise); a cloud too small for that keeps the fixed thresholds.
std::optional<RangeNoiseModel> NoiseModelFor(const std::string& name, const PointCloud& cloud) {
  if (name == "none") return std::nullopt;
  if (name == "tof") return RangeNoiseModel::TimeOfFlight();
  if (name == "kinect") return RangeNoiseModel::Kinect();
  if (name == "laser") return RangeNoiseModel::Laser();
  if (name == "auto") {
    const NoiseEstimate e = EstimateRangeNoise(cloud);
    if (!e.valid) return std::nullopt;
    return e.model;
  }
  throw UsageError("planes: --noise must be auto, none, tof, kinect or laser, got '" + name + "'");
}

GrowThresholds Thresholds(const PlanesOptions& o, const std::optional<RangeNoiseModel>& noise) {
  GrowThresholds t;
  if (o.delta) t.delta_m = *o.delta;
  if (o.epsilon) t.epsilon_m2 = *o.epsilon;
  if (o.gamma) t.gamma_m = *o.gamma;
  if (o.theta) t.theta = *o.theta;
  if (noise) {
    t.noise_aware = true;
    t.noise = *noise;
  }
  return t;
}

SegmentationResult Segment(const PointCloud& cloud, const PlanesOptions& o,
                           const std::optional<RangeNoiseModel>& noise) {
  if (o.method == "grow") {
    GrowConfig c;
    c.thresholds = Thresholds(o, noise);
    c.seed = o.seed;
    return GrowRegionsOrganized(cloud, c);  // hands unorganized clouds to the kd-tree variant
  }
  if (o.method == "grow-largest") {
    GrowLargestConfig c;
    c.thresholds = Thresholds(o, noise);
    c.seed = o.seed;
    return GrowLargestPlanes(cloud, c);
  }
  if (o.method == "ransac-icp") {
    RansacIcpConfig c;
    if (o.epsilon) c.epsilon_m = *o.epsilon;
    if (o.theta) c.min_points = *o.theta;
    if (noise) {
      c.noise_aware = true;
      c.noise = *noise;
    }
    c.seed = o.seed;
    return ExtractPlanesRansacIcp(cloud, c);
  }
  throw UsageError("planes: --method must be grow, grow-largest or ransac-icp, got '" + o.method + "'");
}

void CheckOptions(const PlanesOptions& o) {
  if (o.method != "grow" && o.method != "grow-largest" && o.method != "ransac-icp")
    throw UsageError("planes: --method must be grow, grow-largest or ransac-icp, got '" + o.method + "'");
  if (o.method == "ransac-icp" && (o.delta || o.gamma))
    throw UsageError("planes: --delta and --gamma do not apply to --method ransac-icp");
  if (o.noise != "auto" && o.noise != "none" && o.noise != "tof" && o.noise != "kinect" && o.noise != "laser")
    throw UsageError("planes: --noise must be auto, none, tof, kinect or laser, got '" + o.noise + "'");
}

nlohmann::json PlaneJson(std::size_t id, const SegmentedPlane& p, bool full) {
  const Eigen::Vector3d& n = p.plane.normal;
  nlohmann::json j = {{"id", id},
                      {"normal", {n.x(), n.y(), n.z()}},
                      {"d", p.plane.d},
                      {"points", p.point_count},
                      {"mse", p.mse}};
  if (full) {
    j["centroid"] = {p.centroid.x(), p.centroid.y(), p.centroid.z()};
    j["axis_minor"] = {p.axis_minor.x(), p.axis_minor.y(), p.axis_minor.z()};
    j["axis_major"] = {p.axis_major.x(), p.axis_major.y(), p.axis_major.z()};
    nlohmann::json cov = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) cov.push_back({p.covariance(r, 0), p.covariance(r, 1), p.covariance(r, 2)});
    j["covariance"] = cov;  // of (alpha, beta, d), see SegmentedPlane
  }
  return j;
}

nlohmann::json ResultJson(const SegmentationResult& r, double time_ms, bool full,
                          const std::optional<RangeNoiseModel>& noise) {
  nlohmann::json planes = nlohmann::json::array();
  for (std::size_t k = 0; k < r.planes.size(); ++k) planes.push_back(PlaneJson(k + 1, r.planes[k], full));
  nlohmann::json j = {{"planes", planes},
                      {"unexplained", r.unexplained_count},
                      {"time_ms", time_ms},
                      {"status", ToString(r.status)}};
  // σ(r) = a + b·r + c·r² behind the thresholds; null: the fixed thresholds were used.
  j["noise_model"] = noise ? nlohmann::json{{"a_m", noise->a_m}, {"b", noise->b}, {"c_per_m", noise->c_per_m}}
                           : nlohmann::json(nullptr);
  return j;
}

CommandOutput RunPlanes(const PlanesOptions& o) {
  CheckOptions(o);
  RequireInputFile(o.input);
  const PointCloud cloud = io::ReadCloud(o.input);
  const auto start = std::chrono::steady_clock::now();  // the noise estimate is part of the work
  const std::optional<RangeNoiseModel> noise = NoiseModelFor(o.noise, cloud);
  const SegmentationResult result = Segment(cloud, o, noise);
  const double time_ms = MillisecondsSince(start);
  if (!o.labels_out.empty()) {
    PointCloud labelled;
    labelled.points = cloud.points;
    labelled.width = cloud.width;
    labelled.height = cloud.height;
    labelled.labels = result.labels;
    labelled.frame_id = cloud.frame_id;
    labelled.sensor_pose = cloud.sensor_pose;
    io::WritePcd(o.labels_out, labelled);
  }
  if (!o.image_out.empty()) io::WriteLabelImage(o.image_out, cloud, result.labels);
  if (!o.planes_out.empty())
    io::WriteFileAtomically(o.planes_out, ResultJson(result, time_ms, true, noise).dump(2) + "\n");
  CommandOutput out;
  out.json = ResultJson(result, time_ms, false, noise);
  std::ostringstream s;
  s << o.input << ": " << result.planes.size() << " planes, " << result.unexplained_count
    << " unexplained points, " << time_ms << " ms (" << ToString(result.status) << ")";
  for (std::size_t k = 0; k < result.planes.size(); ++k) {
    const SegmentedPlane& p = result.planes[k];
    s << "\n  " << k + 1 << ": n = (" << p.plane.normal.x() << ", " << p.plane.normal.y() << ", "
      << p.plane.normal.z() << "), d = " << p.plane.d << " m, " << p.point_count << " points, rms "
      << std::sqrt(p.mse) << " m";
  }
  out.summary = s.str();
  return out;
}

}  // namespace

void RegisterPlanes(CLI::App& app, Action& action) {
  CLI::App* sub =
      app.add_subcommand("planes", "plane segmentation: planes (JSON) and per-point labels (PCD)");
  auto o = std::make_shared<PlanesOptions>();
  sub->add_option("IN", o->input, "point file (any format facet reads)")->required();
  sub->add_option("--method", o->method, "grow (seed 000), grow-largest (seed 001) or ransac-icp (seed 003)");
  const GrowThresholds grow;
  const RansacIcpConfig ransac;
  sub->add_option("--delta", o->delta, "δ [m]: max neighbour distance (grow methods; default " +
                                           Number(grow.delta_m) + ")");
  sub->add_option("--epsilon", o->epsilon,
                  "ε: max plane MSE [m²] for grow methods (default " + Number(grow.epsilon_m2) +
                      "), max point-plane distance [m] for ransac-icp (default " + Number(ransac.epsilon_m) +
                      "); fixed thresholds only");
  sub->add_option("--gamma", o->gamma, "γ [m]: max point-plane distance (grow methods; default " +
                                           Number(grow.gamma_m) + "); fixed thresholds only");
  sub->add_option("--theta", o->theta, "θ [points]: planes need more points (default " +
                                           std::to_string(grow.theta) + "; ransac-icp " +
                                           std::to_string(ransac.min_points) + ")");
  sub->add_option("--noise", o->noise,
                  "thresholds from the range noise σ(r) instead of ε and γ: auto (estimated from IN), tof, "
                  "kinect, laser, or none for the fixed ε and γ (default " + o->noise + ")");
  sub->add_option("--seed", o->seed, "random seed (results are deterministic for a seed)");
  sub->add_option("--labels-out", o->labels_out,
                  "write x y z label (uint32, 0 = unexplained) as PCD, same layout as IN");
  sub->add_option("--image-out", o->image_out,
                  "write a PNG picture of the planes (organized: the image; unorganized: a panorama)");
  sub->add_option("-o,--output", o->planes_out, "write the planes (with centroid and covariance) as JSON");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() { return RunPlanes(*o); }; });
}

}  // namespace facet::cli
