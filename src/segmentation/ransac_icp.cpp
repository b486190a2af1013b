// Seed 003 §2: random point + two neighbours -> plane; collect within ε; ICP refinement; remove.
#include "facet/segmentation/ransac_icp.hpp"

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "detail/finalize.hpp"
#include "detail/neighborhoods.hpp"
#include "detail/region_grower.hpp"

namespace facet {

void Validate(const RansacIcpConfig& c) {
  auto fail = [](const std::string& field, const std::string& rule, double value) {
    throw std::invalid_argument("RansacIcpConfig." + field + " must be " + rule + ", got " +
                                std::to_string(value));
  };
  if (!(c.epsilon_m > 0.0) || !std::isfinite(c.epsilon_m)) fail("epsilon_m", "finite and > 0", c.epsilon_m);
  if (c.min_points < 3) fail("min_points", ">= 3", static_cast<double>(c.min_points));
  if (c.icp_iterations < 1) fail("icp_iterations", ">= 1", 0);
  if (c.neighbors < 2 || c.neighbors > 64) fail("neighbors", "in 2..64", static_cast<double>(c.neighbors));
  if (c.pixel_step < 1 || c.pixel_step > 16) fail("pixel_step", "in 1..16", c.pixel_step);
  if (!(c.min_local_support >= 0.0 && c.min_local_support <= 1.0))
    fail("min_local_support", "in [0, 1]", c.min_local_support);
  if (!(c.epsilon_sigmas > 0.0) || !std::isfinite(c.epsilon_sigmas))
    fail("epsilon_sigmas", "finite and > 0", c.epsilon_sigmas);
  if (!(c.max_normalized_mse > 0.0) || !std::isfinite(c.max_normalized_mse))
    fail("max_normalized_mse", "finite and > 0", c.max_normalized_mse);
  if (c.noise_aware) Validate(c.noise);
}

namespace {

class Extractor {
 public:
  Extractor(const PointCloud& cloud, const RansacIcpConfig& config, std::vector<std::uint32_t>& labels)
      : cloud_(cloud), config_(config), labels_(labels), sensor_(detail::SensorOrigin(cloud)) {
    if (!cloud.organized())
      table_ = detail::NeighborTable(cloud, config.neighbors, std::numeric_limits<float>::infinity());
    for (std::uint32_t i = 0; i < labels.size(); ++i)
      if (labels[i] == 0) remaining_.push_back(i);
    if (config.noise_aware) {  // ε per point, once
      tolerance_.assign(cloud.size(), 0.0f);
      for (std::uint32_t i : remaining_)
        tolerance_[i] =
            static_cast<float>(config.epsilon_sigmas * config.noise.Sigma((Point(i) - sensor_).norm()));
    }
  }

  void TestSeed(std::uint32_t seed) {
    if (labels_[seed] != 0) return;
    Neighbours(seed);
    const std::optional<Plane> hypothesis = PlaneThrough(seed);
    if (!hypothesis) return;
    std::size_t support = 0;
    for (std::uint32_t j : ring_) support += Within(*hypothesis, j) ? 1 : 0;
    if (static_cast<double>(support) < config_.min_local_support * static_cast<double>(ring_.size())) return;
    Plane plane = *hypothesis;
    Collect(plane);
    if (inliers_.size() <= config_.min_points) return;
    // Point-to-plane ICP: the closest point on the plane is the projection, so each iteration is
    // a least-squares plane fit to the collected points followed by a new collection.
    for (std::size_t it = 0; it < config_.icp_iterations; ++it) {
      const std::optional<Plane> fit = FitInliers();
      if (!fit) return;
      const std::size_t before = inliers_.size();
      plane = *fit;
      Collect(plane);
      if (inliers_.size() == before || inliers_.size() <= config_.min_points) break;
    }
    if (inliers_.size() <= config_.min_points) return;
    PlaneAccumulator moments(Point(inliers_.front()));
    for (std::uint32_t j : inliers_) moments.Add(Point(j));
    const PlaneFit fit = moments.Fit();
    if (!fit.valid) return;
    // Noise-aware: one plane under the noise model, or a slab across surfaces?
    if (config_.noise_aware && NormalizedMse(fit.plane) > config_.max_normalized_mse) return;
    regions_.push_back(moments);
    const auto id = static_cast<std::uint32_t>(regions_.size());
    for (std::uint32_t j : inliers_) labels_[j] = id;
    std::erase_if(remaining_, [&](std::uint32_t j) { return labels_[j] != 0; });
  }

  const std::vector<PlaneAccumulator>& regions() const { return regions_; }

 private:
  Eigen::Vector3d Point(std::uint32_t i) const { return cloud_.points[i].cast<double>(); }
  bool Within(const Plane& plane, std::uint32_t j) const {
    const double tol = config_.noise_aware ? tolerance_[j] : config_.epsilon_m;
    return std::abs(plane.SignedDistance(Point(j))) < tol;
  }

  // The least-squares plane of the inliers (point-to-plane ICP against a plane: the closest point
  // is the projection).
  std::optional<Plane> FitInliers() const {
    PlaneAccumulator moments(Point(inliers_.front()));
    for (std::uint32_t j : inliers_) moments.Add(Point(j));
    const PlaneFit fit = moments.Fit();
    return fit.valid ? std::optional<Plane>(fit.plane) : std::nullopt;
  }

  // Mean of (distance / σ)² over the inliers: about 1 for one plane under the noise model, larger
  // for a plane bridging two surfaces (noise-aware mode; σ = ε / epsilon_sigmas).
  double NormalizedMse(const Plane& plane) const {
    double sum = 0.0;
    for (std::uint32_t j : inliers_) {
      const double z = plane.SignedDistance(Point(j)) * config_.epsilon_sigmas / tolerance_[j];
      sum += z * z;
    }
    return sum / static_cast<double>(inliers_.size());
  }

  // The seed's free neighbours: pixels `pixel_step` away (organized) or its kd-tree neighbours.
  void Neighbours(std::uint32_t seed) {
    ring_.clear();
    if (cloud_.organized()) {
      const auto s = static_cast<std::int64_t>(config_.pixel_step);
      const std::int64_t u = seed % cloud_.width, v = seed / cloud_.width;
      for (std::int64_t dv = -s; dv <= s; dv += s)
        for (std::int64_t du = -s; du <= s; du += s) {
          if ((du == 0 && dv == 0) || u + du < 0 || v + dv < 0 || u + du >= cloud_.width ||
              v + dv >= cloud_.height)
            continue;
          const auto j = static_cast<std::uint32_t>((v + dv) * cloud_.width + u + du);
          if (labels_[j] == 0) ring_.push_back(j);
        }
    } else {
      detail::TableNeighbors{&table_, config_.neighbors}(seed, [&](std::uint32_t j) {
        if (labels_[j] == 0) ring_.push_back(j);
      });
    }
  }

  // The seed and the two neighbours spanning the largest triangle (best conditioned plane).
  std::optional<Plane> PlaneThrough(std::uint32_t seed) const {
    double best = 0.0;
    std::optional<Plane> plane;
    const Eigen::Vector3d p = Point(seed);
    for (std::size_t a = 0; a < ring_.size(); ++a)
      for (std::size_t b = a + 1; b < ring_.size(); ++b) {
        const double area = (Point(ring_[a]) - p).cross(Point(ring_[b]) - p).squaredNorm();
        if (area > best) {
          best = area;
          plane = Plane::FromPoints(p, Point(ring_[a]), Point(ring_[b]));
        }
      }
    return plane;
  }

  void Collect(const Plane& plane) {
    inliers_.clear();
    for (std::uint32_t j : remaining_)
      if (Within(plane, j)) inliers_.push_back(j);
  }

  const PointCloud& cloud_;
  const RansacIcpConfig& config_;
  std::vector<std::uint32_t>& labels_;
  Eigen::Vector3d sensor_;
  std::vector<std::uint32_t> table_;
  std::vector<std::uint32_t> remaining_;
  std::vector<float> tolerance_;
  std::vector<std::uint32_t> ring_;
  std::vector<std::uint32_t> inliers_;
  std::vector<PlaneAccumulator> regions_;
};

}  // namespace

SegmentationResult ExtractPlanesRansacIcp(const PointCloud& cloud, const RansacIcpConfig& config) {
  Validate(config);
  cloud.CheckConsistent();
  std::vector<std::uint32_t> labels;
  std::size_t valid = 0;
  if (auto status = detail::PrepareLabels(cloud, config.min_points, labels, valid))
    return detail::EmptyResult(cloud, *status);
  Extractor extractor(cloud, config, labels);
  std::mt19937_64 rng(config.seed);
  detail::ForEachInRandomOrder(cloud.size(), rng, [&](std::uint32_t seed) { extractor.TestSeed(seed); });
  return detail::Finalize(cloud, std::move(labels), extractor.regions(), {}, config.min_points);
}

}  // namespace facet
