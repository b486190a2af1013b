#include "facet/search/kd_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <stdexcept>
#include <string>
#include <utility>

namespace facet::search {

void Validate(const KdTreeConfig& config) {
  if (config.leaf_size < 1) throw std::invalid_argument("KdTreeConfig.leaf_size must be >= 1, got 0");
}

namespace kd_tree_detail {  // named (not anonymous): KdTree::Impl holds these types

/// nanoflann's dataset adaptor contract over our copied points.
struct PointsAdaptor {
  const std::vector<Eigen::Vector3f>* points = nullptr;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*points)[i][static_cast<Eigen::Index>(dim)];
  }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                                 PointsAdaptor, 3, std::uint32_t>;

}  // namespace kd_tree_detail

using kd_tree_detail::PointsAdaptor;
using kd_tree_detail::Tree;

struct KdTree::Impl {
  std::vector<Eigen::Vector3f> points;  ///< valid points, compacted
  std::vector<std::uint32_t> original;  ///< compacted index -> cloud index
  PointsAdaptor adaptor;
  std::unique_ptr<Tree> tree;
  // Scratch for knnSearch's output arrays is per call (queries stay const and thread-safe).
};

KdTree::KdTree(const PointCloud& cloud, const KdTreeConfig& config) : impl_(std::make_unique<Impl>()) {
  Validate(config);
  if (cloud.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("KdTree: cloud has more than 2^32-1 points");
  impl_->points.reserve(cloud.size());
  impl_->original.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    impl_->points.push_back(cloud.points[i]);
    impl_->original.push_back(static_cast<std::uint32_t>(i));
  }
  impl_->adaptor.points = &impl_->points;
  impl_->tree =
      std::make_unique<Tree>(3, impl_->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(config.leaf_size));
}

KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

std::size_t KdTree::size() const { return impl_ ? impl_->points.size() : 0; }

std::vector<Neighbor> KdTree::Nearest(const Eigen::Vector3f& query, std::size_t k) const {
  std::vector<Neighbor> out;
  Nearest(query, k, out);
  return out;
}

void KdTree::Nearest(const Eigen::Vector3f& query, std::size_t k, std::vector<Neighbor>& out) const {
  out.clear();
  if (size() == 0 || k == 0 || !query.allFinite()) return;
  k = std::min(k, size());
  // Small fixed buffers on the stack for the common small k; heap beyond.
  constexpr std::size_t kStack = 64;
  std::uint32_t idx_stack[kStack];
  float dist_stack[kStack];
  std::vector<std::uint32_t> idx_heap;
  std::vector<float> dist_heap;
  std::uint32_t* idx = idx_stack;
  float* dist = dist_stack;
  if (k > kStack) {
    idx_heap.resize(k);
    dist_heap.resize(k);
    idx = idx_heap.data();
    dist = dist_heap.data();
  }
  const std::size_t found = impl_->tree->knnSearch(query.data(), k, idx, dist);
  out.resize(found);
  for (std::size_t i = 0; i < found; ++i) out[i] = Neighbor{impl_->original[idx[i]], dist[i]};
}

namespace kd_tree_detail {

/// nanoflann's result-set contract for one neighbour below a bound: a point replaces the best only
/// when strictly nearer (as KNNResultSet with k = 1), and the bound prunes from the first node on.
struct NearestBelow {
  float best;
  std::uint32_t index = 0;
  bool found = false;
  std::size_t size() const { return found ? 1 : 0; }
  bool full() const { return true; }
  float worstDist() const { return best; }
  bool addPoint(float dist, std::uint32_t i) {
    if (dist < best) {
      best = dist;
      index = i;
      found = true;
    }
    return true;
  }
};

}  // namespace kd_tree_detail

bool KdTree::NearestWithin(const Eigen::Vector3f& query, float max_squared_distance, Neighbor& out) const {
  if (size() == 0 || !(max_squared_distance >= 0.0f) || !query.allFinite()) return false;
  // Strictly below the next float: squared distances equal to the bound are kept.
  kd_tree_detail::NearestBelow result{std::nextafter(max_squared_distance, std::numeric_limits<float>::infinity())};
  impl_->tree->findNeighbors(result, query.data(), nanoflann::SearchParams());
  if (!result.found) return false;
  out = Neighbor{impl_->original[result.index], result.best};
  return true;
}

std::vector<Neighbor> KdTree::Radius(const Eigen::Vector3f& query, float radius) const {
  std::vector<Neighbor> out;
  Radius(query, radius, out);
  return out;
}

void KdTree::Radius(const Eigen::Vector3f& query, float radius, std::vector<Neighbor>& out) const {
  out.clear();
  if (size() == 0 || !(radius >= 0.0f) || !query.allFinite()) return;
  std::vector<std::pair<std::uint32_t, float>> matches;
  // nanoflann's L2 "distance" is squared; its radius result set keeps d² < r², we want <=.
  const float r2 = std::nextafter(radius * radius, std::numeric_limits<float>::infinity());
  impl_->tree->radiusSearch(query.data(), r2, matches, nanoflann::SearchParams(32, 0.0f, true));
  out.reserve(matches.size());
  for (const auto& [i, d2] : matches) out.push_back(Neighbor{impl_->original[i], d2});
}

}  // namespace facet::search
