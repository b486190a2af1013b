// Seed 003 §2: random point + two neighbours -> plane; collect within ε; ICP refinement; remove.
#include "facet/segmentation/ransac_icp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "detail/finalize.hpp"
#include "detail/local_offsets.hpp"
#include "detail/merge.hpp"
#include "detail/neighborhoods.hpp"
#include "detail/refine.hpp"
#include "detail/region_grower.hpp"
#include "detail/thin_strips.hpp"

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
  if (c.local_fit_radius > 16) fail("local_fit_radius", "in 0..16", c.local_fit_radius);
  if (c.noise_aware) Validate(c.noise);
  Validate(c.local_offsets);
}

namespace {

/// Rounds of the local refit of a hypothesis to the seed's window (noise-aware mode).
constexpr int kLocalFitRounds = 3;

class Extractor {
 public:
  Extractor(const PointCloud& cloud, const RansacIcpConfig& config, std::vector<std::uint32_t>& labels)
      : cloud_(cloud), config_(config), labels_(labels), sensor_(detail::SensorOrigin(cloud)) {
    if (!cloud.organized())
      table_ = detail::NeighborTable(cloud, config.neighbors, std::numeric_limits<float>::infinity());
    for (std::uint32_t i = 0; i < labels.size(); ++i)
      if (labels[i] == 0) remaining_.push_back(i);
    if (config.noise_aware) {  // k·σ(r) per point, and along the ray its unit ray, once
      tolerance_.assign(cloud.size(), 0.0f);
      if (AlongRay()) ray_.assign(cloud.size(), Eigen::Vector3f::Zero());
      for (std::uint32_t i : remaining_) {
        const Eigen::Vector3d ray = Point(i) - sensor_;
        const double range = ray.norm();
        tolerance_[i] = static_cast<float>(config.epsilon_sigmas * config.noise.Sigma(range));
        if (AlongRay() && range > 0.0) ray_[i] = (ray / range).cast<float>();
      }
    }
    if (Connected())
      visit_.assign(cloud.size(), 0);
    else
      BuildChunks();
  }

  void TestSeed(std::uint32_t seed) {
    if (labels_[seed] != 0) return;
    seed_ = seed;
    Neighbours(seed);
    const std::optional<Plane> hypothesis = PlaneThrough(seed);
    if (!hypothesis) return;
    std::size_t support = 0;
    for (std::uint32_t j : ring_) support += Within(*hypothesis, j, false) ? 1 : 0;
    if (static_cast<double>(support) < config_.min_local_support * static_cast<double>(ring_.size())) return;
    Plane plane = *hypothesis;
    if (AlongRay() && !FitLocally(seed, plane)) return;
    // Noise-aware: first capture the surface with the k·σ(r) slab, then settle on its points with
    // the slab along the ray (below); a plane whose ICP does not settle within the limit is dropped.
    if (!Refine(plane, false)) return;
    if (AlongRay() && !Refine(plane, true)) return;
    const PlaneAccumulator moments = InlierMoments();
    const PlaneFit fit = moments.Fit();
    if (!fit.valid) return;
    // Noise-aware: one plane under the noise model, or a slab across surfaces?
    if (config_.noise_aware && NormalizedMse(fit.plane) > config_.max_normalized_mse) return;
    regions_.push_back(moments);
    const auto id = static_cast<std::uint32_t>(regions_.size());
    for (std::uint32_t j : inliers_) labels_[j] = id;
    if (Connected()) return;  // the connected collection reads labels_, not remaining_
    std::erase_if(remaining_, [&](std::uint32_t j) { return labels_[j] != 0; });
    BuildChunks();
  }

  // along_ray or connected_collection: planes hand the points near an intersection (within ε of
  // both) to whichever plane came first; the grower's boundary passes give each such point to the adjacent plane it fits best
  // (distance / |n·u|), with the planes refitted. RANSAC has no δ: every neighbour counts, and
  // a point still moves only onto a plane within k·σ(r) of it.
  void RefineLabels() {
    if (!AlongRay() && !Connected()) return;
    detail::GrowRule rule;
    rule.delta_sq = std::numeric_limits<float>::infinity();
    rule.gamma = config_.epsilon_m;
    rule.noise_aware = true;
    rule.noise = config_.noise;
    rule.k_gamma = config_.epsilon_sigmas;
    rule.sensor = sensor_;
    auto passes = [&] {
      if (Connected()) detail::MergeCoplanarRegions(cloud_.points, labels_, regions_, rule, 0);
      if (cloud_.organized())
        detail::RefineRegions(cloud_, labels_, regions_, rule,
                              detail::ImageNeighbors{cloud_.width, cloud_.height});
      else
        detail::RefineRegions(cloud_, labels_, regions_, rule,
                              detail::TableNeighbors{&table_, config_.neighbors});
    };
    if (Connected()) {
      // A connected collection stops at whatever cuts its surface apart in the data (a table's legs
      // and shadow on the floor), so one surface may come out as several planes: the grower's
      // coplanar merge joins every pair whose union would pass the same one-surface check
      // (ε = max_normalized_mse · σ(r)² at the union's centroid), best first.
      rule.k_epsilon_sq = config_.max_normalized_mse;
    }
    passes();
    // Parts of a plane offset from it (a table's faces under its top) are tested as seeds again.
    detail::SplitLocalOffsets(
        cloud_, labels_, regions_, rule, config_.local_offsets, config_.min_points,
        [&](const std::vector<detail::ReleasedPoint>& released) {
          if (!Connected()) {  // the unbounded slab collects from remaining_
            remaining_.clear();
            for (const detail::ReleasedPoint& r : released) remaining_.push_back(r.index);
            BuildChunks();
          }
          for (const detail::ReleasedPoint& r : released) TestSeed(r.index);
        },
        passes);
  }

  const std::vector<PlaneAccumulator>& regions() const { return regions_; }

 private:
  Eigen::Vector3d Point(std::uint32_t i) const { return cloud_.points[i].cast<double>(); }
  bool AlongRay() const { return config_.noise_aware && config_.along_ray; }
  // along_ray keeps the unbounded slab: with both, the simulated Kinect room's table side face
  // was lost (docs/planes.md).
  bool Connected() const { return config_.noise_aware && config_.connected_collection && !config_.along_ray; }

  // ε of point j for `plane`. Noise-aware: k·σ(r), or along the ray k·σ(r)·|n·u| (range noise
  // moves a point along its unit ray u, so its distance to a plane of normal n has σ(r)·|n·u|;
  // |n·u| at least detail::kMinRayCosine, as in the grower's refinement).
  double Tolerance(const Plane& plane, std::uint32_t j, bool along_ray) const {
    if (!along_ray || !config_.noise_aware) return SlabTolerance(j);
    const double cosine = std::abs(plane.normal.dot(ray_[j].cast<double>()));
    return tolerance_[j] * std::max(cosine, detail::kMinRayCosine);
  }
  // The slab's ε of point j: k·σ(r) (noise-aware) or the fixed ε.
  double SlabTolerance(std::uint32_t j) const {
    return config_.noise_aware ? static_cast<double>(tolerance_[j]) : config_.epsilon_m;
  }
  bool Within(const Plane& plane, std::uint32_t j, bool along_ray) const {
    return std::abs(plane.SignedDistance(Point(j))) < Tolerance(plane, j, along_ray);
  }

  // Point-to-plane ICP: the closest point on the plane is the projection, so each iteration is
  // a least-squares plane fit to the collected points followed by a new collection. False when
  // too few points remain, or (noise-aware) when the collection still changes after the limit.
  bool Refine(Plane& plane, bool along_ray) {
    // The slab along the ray is within the k·σ(r) slab: settle among the points it captured.
    if (along_ray) captured_.swap(inliers_);
    auto collect = [&] {
      if (along_ray)
        CollectAlongRay(plane);
      else if (Connected())
        CollectConnected(plane);
      else
        CollectRemaining(plane);
    };
    collect();
    if (inliers_.size() <= config_.min_points) return false;
    for (std::size_t it = 0; it < config_.icp_iterations; ++it) {
      const std::optional<Plane> fit = FitInliers();
      if (!fit) return false;
      const std::size_t before = inliers_.size();
      plane = *fit;
      collect();
      if (inliers_.size() <= config_.min_points) return false;
      if (inliers_.size() == before) return true;
    }
    return !AlongRay();  // the paper's mode keeps the last collection
  }

  // Noise-aware: three points a few pixels apart fix no plane when σ(r) is as large as their
  // spacing (Kinect at 4–5 m), and ICP from such a plane crawls. The hypothesis is refit to the
  // seed's free window points within ε (kLocalFitRounds), and the seed is dropped unless
  // min_local_support of them lie within ε of the result.
  bool FitLocally(std::uint32_t seed, Plane& plane) {
    if (config_.local_fit_radius == 0) return true;
    Window(seed);
    std::size_t count = 0;
    for (int round = 0; round < kLocalFitRounds; ++round) {
      PlaneAccumulator moments(Point(seed));
      count = 0;
      for (std::uint32_t j : window_)
        if (Within(plane, j, false)) {
          moments.Add(Point(j));
          ++count;
        }
      if (count < 3) return false;
      const PlaneFit fit = moments.Fit();
      if (!fit.valid) return false;
      plane = fit.plane;
    }
    return static_cast<double>(count) >= config_.min_local_support * static_cast<double>(window_.size());
  }

  // The seed's free window: (2R+1)² pixels `pixel_step` apart (organized), or its kd-tree
  // neighbours and theirs (unorganized).
  void Window(std::uint32_t seed) {
    window_.clear();
    if (cloud_.organized()) {
      const auto s = static_cast<std::int64_t>(config_.pixel_step);
      const auto r = static_cast<std::int64_t>(config_.local_fit_radius);
      const std::int64_t u = seed % cloud_.width, v = seed / cloud_.width;
      for (std::int64_t dv = -r; dv <= r; ++dv)
        for (std::int64_t du = -r; du <= r; ++du) {
          const std::int64_t uu = u + du * s, vv = v + dv * s;
          if (uu < 0 || vv < 0 || uu >= cloud_.width || vv >= cloud_.height) continue;
          const auto j = static_cast<std::uint32_t>(vv * cloud_.width + uu);
          if (labels_[j] == 0) window_.push_back(j);
        }
      return;
    }
    const detail::TableNeighbors neighbours{&table_, config_.neighbors};
    window_.push_back(seed);
    neighbours(seed, [&](std::uint32_t j) {
      window_.push_back(j);
      neighbours(j, [&](std::uint32_t k) { window_.push_back(k); });
    });
    std::sort(window_.begin(), window_.end());
    window_.erase(std::unique(window_.begin(), window_.end()), window_.end());
    std::erase_if(window_, [&](std::uint32_t j) { return labels_[j] != 0; });
  }

  // The least-squares plane of the inliers (point-to-plane ICP against a plane: the closest point
  // is the projection).
  std::optional<Plane> FitInliers() const {
    const PlaneFit fit = InlierMoments().Fit();
    return fit.valid ? std::optional<Plane>(fit.plane) : std::nullopt;
  }

  // The moments of the current collection (inliers_, not empty).
  // The moments of the first n inliers (all by default).
  PlaneAccumulator InlierMoments(std::size_t n = std::numeric_limits<std::size_t>::max()) const {
    PlaneAccumulator moments(Point(inliers_.front()));
    n = std::min(n, inliers_.size());
    for (std::size_t k = 0; k < n; ++k) moments.Add(Point(inliers_[k]));
    return moments;
  }

  // Mean of (distance / σ_d)² over the inliers, σ_d = σ(r) (along_ray: σ(r)·|n·u|, the noise of
  // a point's distance to the plane): about 1 for one plane under the noise model, larger for a plane
  // bridging two surfaces (noise-aware mode; σ = ε / epsilon_sigmas).
  double NormalizedMse(const Plane& plane) const {
    return NormalizedSquaredSum(plane, inliers_.size()) / static_cast<double>(inliers_.size());
  }
  // Σ (distance / σ_d)² over the first n inliers (NormalizedMse's sum).
  double NormalizedSquaredSum(const Plane& plane, std::size_t n) const {
    double sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t j = inliers_[k];
      const double z =
          plane.SignedDistance(Point(j)) * config_.epsilon_sigmas / Tolerance(plane, j, AlongRay());
      sum += z * z;
    }
    return sum;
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

  // Chunks of kChunk consecutive entries of remaining_ with their points' bounding box and largest
  // ε: a chunk whose box lies farther than that ε from a plane has no inlier of it (exact).
  static constexpr std::size_t kChunk = 64;
  struct Chunk {
    Eigen::Vector3d center, half;  ///< bounding box of the chunk's points [m]
    double max_tolerance = 0.0;    ///< largest ε of its points [m]
  };
  void BuildChunks() {
    chunks_.clear();
    for (std::size_t b = 0; b < remaining_.size(); b += kChunk) {
      const std::size_t e = std::min(b + kChunk, remaining_.size());
      Eigen::Vector3f lo = cloud_.points[remaining_[b]], hi = lo;
      double tolerance = 0.0;
      for (std::size_t k = b; k < e; ++k) {
        const std::uint32_t j = remaining_[k];
        lo = lo.cwiseMin(cloud_.points[j]);
        hi = hi.cwiseMax(cloud_.points[j]);
        tolerance = std::max(tolerance, SlabTolerance(j));
      }
      chunks_.push_back({0.5 * (lo.cast<double>() + hi.cast<double>()), 0.5 * (hi.cast<double>() - lo.cast<double>()),
                         tolerance});
    }
  }
  // Collect from remaining_ (the k·σ(r) slab or the fixed ε), chunk by chunk in remaining_'s order:
  // the same inliers in the same order as testing every point. Over a point p of the box,
  // |n·p + d| >= |n·c + d| − Σ|n_i|·h_i; the 1e-9 m margin covers the rounding of that bound.
  void CollectRemaining(const Plane& plane) {
    inliers_.resize(remaining_.size());
    std::size_t n = 0;
    for (std::size_t c = 0; c < chunks_.size(); ++c) {
      const Chunk& chunk = chunks_[c];
      const double reach = plane.normal.cwiseAbs().dot(chunk.half);
      if (std::abs(plane.SignedDistance(chunk.center)) - reach > chunk.max_tolerance + 1e-9) continue;
      const std::size_t e = std::min((c + 1) * kChunk, remaining_.size());
      for (std::size_t k = c * kChunk; k < e; ++k) {
        const std::uint32_t j = remaining_[k];
        if (std::abs(plane.SignedDistance(Point(j))) < SlabTolerance(j)) inliers_[n++] = j;
      }
    }
    inliers_.resize(n);
  }

  // The bounded, connected collection (connected_collection): the free points within the k·σ(r)
  // slab that are connected to the seed through such points, in breadth-first order from the
  // seed (8-neighbourhood of the image, or the kd-tree neighbours). An unbounded plane through a
  // curved surface (CAPE's tunnel wall) collects a band that fills its slab about uniformly and is
  // rejected by the one-surface check after all ICP rounds, removing nothing, and every seed on
  // the surface starts such a band (docs/planes.md, session 11). Here the growth stops where the
  // collection stops being one plane under the noise model: as it grows by half (from the size
  // limit on), its part so far is fitted and tested as the kept planes are (`OnePlane`); the
  // first part that fails cuts the collection back to the last part that passed. A start on a
  // curved surface so costs its local patch, and the patch (one plane within the noise) is kept.
  // On a plane the growth does not stop: the collection is the plane's connected part of the slab.
  void CollectConnected(const Plane& plane) {
    inliers_.clear();
    if (++stamp_ == 0) {  // wrapped: clear the marks once every 2^32 collections
      std::fill(visit_.begin(), visit_.end(), 0u);
      stamp_ = 1;
    }
    auto visit = [&](std::uint32_t j) {
      if (labels_[j] != 0 || visit_[j] == stamp_) return;
      visit_[j] = stamp_;
      if (std::abs(plane.SignedDistance(Point(j))) < SlabTolerance(j)) inliers_.push_back(j);
    };
    visit(seed_);
    if (inliers_.empty()) ForEachNeighbour(seed_, visit);  // the refit left the seed just outside ε
    std::size_t passed = 0, check = config_.min_points + 1;
    for (std::size_t head = 0; head < inliers_.size(); ++head) {
      for (; inliers_.size() >= check; check += check / 2) {
        if (!OnePlane(check)) {
          inliers_.resize(passed);
          return;
        }
        passed = check;
      }
      ForEachNeighbour(inliers_[head], visit);
    }
    if (inliers_.size() > passed && !OnePlane(inliers_.size())) inliers_.resize(passed);
  }

  // The first n collected points are one plane under the noise model: the mean (distance / σ(r))²
  // to their least-squares plane is at most max_normalized_mse (the test a kept plane passes).
  // (Connected() excludes along_ray, so Tolerance is the slab's k·σ(r) here.)
  bool OnePlane(std::size_t n) const {
    const PlaneFit fit = InlierMoments(n).Fit();
    return fit.valid && NormalizedSquaredSum(fit.plane, n) <= config_.max_normalized_mse * static_cast<double>(n);
  }

  // The points adjacent to i: its 8 image neighbours (organized) or its kd-tree neighbours.
  template <class F>
  void ForEachNeighbour(std::uint32_t i, F&& f) const {
    if (cloud_.organized())
      detail::ImageNeighbors{cloud_.width, cloud_.height}(i, f);
    else
      detail::TableNeighbors{&table_, config_.neighbors}(i, f);
  }

  // Along the ray, among the points the slab captured (captured_). The tolerance is at most
  // k·σ(r), so most points fail the plain test before the ray is read.
  void CollectAlongRay(const Plane& plane) {
    inliers_.resize(captured_.size());  // written in place: push_back is a call per inlier here
    std::size_t n = 0;
    for (std::uint32_t j : captured_) {
      const double d = std::abs(plane.SignedDistance(Point(j)));
      if (d < tolerance_[j] && d < Tolerance(plane, j, true)) inliers_[n++] = j;
    }
    inliers_.resize(n);
  }

  const PointCloud& cloud_;
  const RansacIcpConfig& config_;
  std::vector<std::uint32_t>& labels_;
  Eigen::Vector3d sensor_;
  std::vector<std::uint32_t> table_;
  std::vector<std::uint32_t> remaining_;
  std::vector<Chunk> chunks_;         ///< over remaining_, see BuildChunks
  std::vector<float> tolerance_;      ///< k·σ(r) per point (noise-aware)
  std::vector<Eigen::Vector3f> ray_;  ///< unit ray per point (along_ray)
  std::vector<std::uint32_t> ring_;
  std::vector<std::uint32_t> window_;
  std::vector<std::uint32_t> captured_;
  std::vector<std::uint32_t> inliers_;
  std::vector<std::uint32_t> visit_;  ///< connected_collection: stamp_ of the last collection that saw each point
  std::uint32_t stamp_ = 0;
  std::uint32_t seed_ = 0;            ///< the seed under test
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
  extractor.RefineLabels();
  return detail::Finalize(cloud, std::move(labels), extractor.regions(), {}, config.min_points);
}

}  // namespace facet
