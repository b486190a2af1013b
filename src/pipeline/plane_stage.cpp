#include "facet/pipeline/plane_stage.hpp"

#include <array>
#include <chrono>
#include <utility>

#include "facet/segmentation/noise_estimation.hpp"

namespace facet::pipeline {
namespace {


std::optional<RangeNoiseModel> NoiseModelFor(NoiseSource source, const PointCloud& cloud) {
  switch (source) {
    case NoiseSource::kNone: return std::nullopt;
    case NoiseSource::kTof: return RangeNoiseModel::TimeOfFlight();
    case NoiseSource::kKinect: return RangeNoiseModel::Kinect();
    case NoiseSource::kLaser: return RangeNoiseModel::Laser();
    case NoiseSource::kAuto: {
      const NoiseEstimate e = EstimateRangeNoise(cloud);
      if (!e.valid) return std::nullopt;  // too small to estimate: the fixed thresholds
      return e.model;
    }
  }
  return std::nullopt;
}

GrowThresholds WithNoise(GrowThresholds t, const std::optional<RangeNoiseModel>& noise) {
  if (noise) {
    t.noise_aware = true;
    t.noise = *noise;
  }
  return t;
}

nlohmann::json PlaneJson(std::size_t id, const SegmentedPlane& p, bool full) {
  const Eigen::Vector3d& n = p.plane.normal;
  nlohmann::json j = {
      {"id", id}, {"normal", {n.x(), n.y(), n.z()}}, {"d", p.plane.d}, {"points", p.point_count}, {"mse", p.mse}};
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

}  // namespace

std::string ToString(PlaneMethod method) {
  for (const auto& [m, name] : kPlaneMethodNames)
    if (m == method) return std::string(name);
  return "unknown";
}

std::string ToString(NoiseSource source) {
  for (const auto& [s, name] : kNoiseSourceNames)
    if (s == source) return std::string(name);
  return "unknown";
}

std::optional<PlaneMethod> ParsePlaneMethod(std::string_view name) {
  for (const auto& [m, n] : kPlaneMethodNames)
    if (n == name) return m;
  return std::nullopt;
}

std::optional<NoiseSource> ParseNoiseSource(std::string_view name) {
  for (const auto& [s, n] : kNoiseSourceNames)
    if (n == name) return s;
  return std::nullopt;
}

PlaneStageResult SegmentPlanes(const PointCloud& cloud, const PlaneStageConfig& config) {
  const auto start = std::chrono::steady_clock::now();  // the noise estimate is part of the work
  PlaneStageResult out;
  out.noise = NoiseModelFor(config.noise, cloud);
  switch (config.method) {
    case PlaneMethod::kGrow: {
      GrowConfig c = config.grow;
      c.thresholds = WithNoise(config.thresholds, out.noise);
      c.seed = config.seed;
      out.segmentation = GrowRegionsOrganized(cloud, c);  // hands unorganized clouds to the kd-tree variant
      break;
    }
    case PlaneMethod::kGrowLargest: {
      GrowLargestConfig c = config.grow_largest;
      c.thresholds = WithNoise(config.thresholds, out.noise);
      c.seed = config.seed;
      out.segmentation = GrowLargestPlanes(cloud, c);
      break;
    }
    case PlaneMethod::kRansacIcp: {
      RansacIcpConfig c = config.ransac_icp;
      if (out.noise) {
        c.noise_aware = true;
        c.noise = *out.noise;
      }
      c.seed = config.seed;
      out.segmentation = ExtractPlanesRansacIcp(cloud, c);
      break;
    }
  }
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

nlohmann::json PlanesJson(const PlaneStageResult& result, bool full) {
  const SegmentationResult& r = result.segmentation;
  nlohmann::json planes = nlohmann::json::array();
  for (std::size_t k = 0; k < r.planes.size(); ++k) planes.push_back(PlaneJson(k + 1, r.planes[k], full));
  nlohmann::json j = {{"planes", planes},
                      {"unexplained", r.unexplained_count},
                      {"time_ms", result.time_ms},
                      {"status", ToString(r.status)}};
  // σ(r) = a + b·r + c·r² behind the thresholds; null: the fixed thresholds were used.
  const auto& noise = result.noise;
  j["noise_model"] = noise ? nlohmann::json{{"a_m", noise->a_m}, {"b", noise->b}, {"c_per_m", noise->c_per_m}}
                           : nlohmann::json(nullptr);
  return j;
}

}  // namespace facet::pipeline
