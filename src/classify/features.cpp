#include "facet/classify/features.hpp"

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

ScaleSelectionResult FixedRadiusScales(const PointCloud& cloud, const search::KdTree& tree,
                                       const std::vector<std::size_t>& queries,
                                       const FixedScaleConfig& config) {
  Validate(config);
  ScaleSelectionResult r;
  r.points.resize(queries.size());
  std::vector<search::Neighbor> nn;
  const auto radius = static_cast<float>(config.radius_m);
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const std::size_t i = queries[q];
    if (i >= cloud.size()) throw std::invalid_argument("FixedRadiusScales: query index out of range");
    PointScale& s = r.points[q];
    if (cloud.IsValid(i)) {
      tree.Radius(cloud.points[i], radius, nn);
      if (nn.size() > config.max_neighbors) nn.resize(config.max_neighbors);
      const Eigen::Vector3d p = cloud.points[i].cast<double>();
      PlaneAccumulator m(p);
      for (const auto& n : nn) m.Add(cloud.points[n.index].cast<double>());
      const PlaneFit fit = m.Fit();
      s.k = static_cast<std::uint32_t>(nn.size());
      s.radius_m = nn.empty() ? 0.0f : std::sqrt(nn.back().squared_distance);
      s.iterations = 1;
      if (nn.size() < config.k_min)
        s.status = ScaleStatus::kTooFewNeighbors;
      else if (!(s.radius_m > 0))
        s.status = ScaleStatus::kDuplicates;
      else
        s.status = fit.valid ? ScaleStatus::kConverged : ScaleStatus::kCollinear;
      if (HasEigenvalues(s.status)) s.eigenvalues = fit.eigenvalues;
      if (s.status == ScaleStatus::kConverged) {
        Eigen::Vector3d n = fit.plane.normal;
        if (n.dot(cloud.sensor_pose.translation - p) < 0.0) n = -n;
        s.normal = n.cast<float>();
      }
    }
    if (s.status == ScaleStatus::kConverged) ++r.converged;
    if (!HasEigenvalues(s.status)) ++r.degenerate;
  }
  return r;
}

}  // namespace facet::classify
