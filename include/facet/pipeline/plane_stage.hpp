#pragma once
/// \file The plane stage shared by `facet planes` and `facet run`: one of the three segmentation
/// methods, fixed or noise-aware thresholds, and the planes as JSON.
#include <nlohmann/json.hpp>
#include <array>
#include <utility>
#include <optional>
#include <string>
#include <string_view>

#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/grow_largest.hpp"
#include "facet/segmentation/noise_model.hpp"
#include "facet/segmentation/ransac_icp.hpp"
#include "facet/segmentation/region_growing.hpp"

namespace facet::pipeline {

enum class PlaneMethod : std::uint8_t {
  kGrow,         ///< "grow": seed 000 incremental region growing (GrowRegionsOrganized)
  kGrowLargest,  ///< "grow-largest": seed 001, the largest of several regions per round
  kRansacIcp,    ///< "ransac-icp": seed 003, RANSAC seeds refined by point-to-plane ICP
};

/// Where the σ(range) of the noise-aware thresholds comes from.
enum class NoiseSource : std::uint8_t {
  kNone,    ///< "none": the fixed thresholds (γ, ε) of the method's config
  kAuto,    ///< "auto": estimated from the cloud (EstimateRangeNoise); fixed thresholds when it cannot be
  kTof,     ///< "tof": RangeNoiseModel::TimeOfFlight()
  kKinect,  ///< "kinect": RangeNoiseModel::Kinect()
  kLaser,   ///< "laser": RangeNoiseModel::Laser()
};

/// The names of the methods and noise sources (CLI flags, run config, JSON).
inline constexpr std::array<std::pair<PlaneMethod, std::string_view>, 3> kPlaneMethodNames{
    {{PlaneMethod::kGrow, "grow"}, {PlaneMethod::kGrowLargest, "grow-largest"}, {PlaneMethod::kRansacIcp, "ransac-icp"}}};
inline constexpr std::array<std::pair<NoiseSource, std::string_view>, 5> kNoiseSourceNames{{{NoiseSource::kNone, "none"},
                                                                                          {NoiseSource::kAuto, "auto"},
                                                                                          {NoiseSource::kTof, "tof"},
                                                                                          {NoiseSource::kKinect, "kinect"},
                                                                                          {NoiseSource::kLaser, "laser"}}};

std::string ToString(PlaneMethod method);
std::string ToString(NoiseSource source);
/// nullopt for an unknown name.
std::optional<PlaneMethod> ParsePlaneMethod(std::string_view name);
std::optional<NoiseSource> ParseNoiseSource(std::string_view name);

struct PlaneStageConfig {
  PlaneMethod method = PlaneMethod::kGrow;
  NoiseSource noise = NoiseSource::kNone;
  /// δ, ε, γ, θ of both growing methods (grow.thresholds and grow_largest.thresholds are replaced
  /// by this one).
  GrowThresholds thresholds;
  GrowConfig grow;
  GrowLargestConfig grow_largest;
  RansacIcpConfig ransac_icp;
  std::uint64_t seed = 0;  ///< seeds every method's random choices
};

struct PlaneStageResult {
  SegmentationResult segmentation;
  std::optional<RangeNoiseModel> noise;  ///< the σ(r) behind the thresholds; nullopt: fixed thresholds
  double time_ms = 0.0;                  ///< noise estimate plus segmentation, without I/O
};

/// Runs the configured method. Throws std::invalid_argument for an invalid config.
PlaneStageResult SegmentPlanes(const PointCloud& cloud, const PlaneStageConfig& config);

/// {"planes":[{"id","normal","d","points","mse"(, "centroid","axis_minor","axis_major","covariance")}],
///  "unexplained","time_ms","status","noise_model"}; `full` adds the per-plane geometry.
nlohmann::json PlanesJson(const PlaneStageResult& result, bool full);

}  // namespace facet::pipeline
