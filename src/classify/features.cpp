#include "facet/classify/features.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "facet/core/plane_accumulator.hpp"

namespace facet::classify {

std::string ToString(FeatureNormalization n) { return n == FeatureNormalization::kRaw ? "raw" : "sum"; }

FeatureNormalization ParseFeatureNormalization(const std::string& text) {
  if (text == "raw") return FeatureNormalization::kRaw;
  if (text == "sum") return FeatureNormalization::kSum;
  throw std::invalid_argument("feature normalization must be 'raw' or 'sum', got '" + text + "'");
}

Eigen::Vector3d SaliencyFeatures(const Eigen::Vector3d& l, FeatureNormalization normalization) {
  Eigen::Vector3d f(l(0), l(1) - l(0), l(2) - l(1));  // eq. 21
  if (normalization == FeatureNormalization::kSum) {
    const double total = l.sum();
    f = total > 0 ? Eigen::Vector3d(f / total) : Eigen::Vector3d::Zero();
  }
  return f;
}

void Validate(const FixedScaleConfig& c) {
  if (!(c.radius_m > 0) || !std::isfinite(c.radius_m))
    throw std::invalid_argument("FixedScaleConfig.radius_m = " + std::to_string(c.radius_m) +
                                ": must be > 0");
  if (c.k_min < 3)
    throw std::invalid_argument("FixedScaleConfig.k_min = " + std::to_string(c.k_min) + ": must be >= 3");
  if (c.max_neighbors < c.k_min)
    throw std::invalid_argument("FixedScaleConfig.max_neighbors = " + std::to_string(c.max_neighbors) +
                                ": must be >= k_min");
}

namespace {

/// The features of the nearest min(n, max_neighbors) of `nn` (sorted), as FixedRadiusScales describes.
void FixedNeighborhood(const PointCloud& cloud, const Eigen::Vector3d& p,
                       const std::vector<search::Neighbor>& nn, std::size_t n, const FixedScaleConfig& config,
                       PointScale& s) {
  n = std::min<std::size_t>(n, config.max_neighbors);
  PlaneAccumulator m(p);
  for (std::size_t j = 0; j < n; ++j) m.Add(cloud.points[nn[j].index].cast<double>());
  const PlaneFit fit = m.Fit();
  s.k = static_cast<std::uint32_t>(n);
  s.radius_m = n == 0 ? 0.0f : std::sqrt(nn[n - 1].squared_distance);
  s.iterations = 1;
  if (n < config.k_min)
    s.status = ScaleStatus::kTooFewNeighbors;
  else if (!(s.radius_m > 0))
    s.status = ScaleStatus::kDuplicates;
  else
    s.status = fit.valid ? ScaleStatus::kConverged : ScaleStatus::kCollinear;
  if (HasEigenvalues(s.status)) s.eigenvalues = fit.eigenvalues;
  if (s.status == ScaleStatus::kConverged) {
    Eigen::Vector3d normal = fit.plane.normal;
    if (normal.dot(cloud.sensor_pose.translation - p) < 0.0) normal = -normal;
    s.normal = normal.cast<float>();
  }
}

}  // namespace

std::vector<ScaleSelectionResult> MultiRadiusScales(const PointCloud& cloud, const search::KdTree& tree,
                                                    const std::vector<std::size_t>& queries,
                                                    const std::vector<double>& radii_m,
                                                    const FixedScaleConfig& config) {
  if (radii_m.empty()) throw std::invalid_argument("MultiRadiusScales: no radius");
  for (double r : radii_m) {
    FixedScaleConfig c = config;
    c.radius_m = r;
    Validate(c);
  }
  std::vector<ScaleSelectionResult> out(radii_m.size());
  for (auto& r : out) r.points.resize(queries.size());
  const auto largest = static_cast<float>(*std::max_element(radii_m.begin(), radii_m.end()));
  std::vector<search::Neighbor> nn;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const std::size_t i = queries[q];
    if (i >= cloud.size()) throw std::invalid_argument("FixedRadiusScales: query index out of range");
    if (!cloud.IsValid(i)) continue;  // kInvalidPoint
    tree.Radius(cloud.points[i], largest, nn);
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    for (std::size_t s = 0; s < radii_m.size(); ++s) {
      const auto squared = static_cast<float>(radii_m[s]) * static_cast<float>(radii_m[s]);
      const auto within =
          std::upper_bound(nn.begin(), nn.end(), squared,
                           [](float v, const search::Neighbor& n) { return v < n.squared_distance; });
      FixedNeighborhood(cloud, p, nn, static_cast<std::size_t>(within - nn.begin()), config,
                        out[s].points[q]);
    }
  }
  for (auto& r : out)
    for (const PointScale& s : r.points) {
      if (s.status == ScaleStatus::kConverged) ++r.converged;
      if (!HasEigenvalues(s.status)) ++r.degenerate;
    }
  return out;
}

ScaleSelectionResult FixedRadiusScales(const PointCloud& cloud, const search::KdTree& tree,
                                       const std::vector<std::size_t>& queries,
                                       const FixedScaleConfig& config) {
  return std::move(MultiRadiusScales(cloud, tree, queries, {config.radius_m}, config).front());
}

}  // namespace facet::classify
