#include "detail/neighbor_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <stdexcept>

namespace facet::classify::detail {

/// [points] at most per leaf (speed only; results do not depend on it).
constexpr std::size_t kNeighborSearchLeafSize = 32;

namespace neighbor_search_detail {  // named (not anonymous): NeighborSearch::Impl holds these types

/// nanoflann's dataset adaptor contract over the copied valid points.
struct Points {
  std::vector<Eigen::Vector3f> xyz;
  std::size_t kdtree_get_point_count() const { return xyz.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return xyz[i][static_cast<Eigen::Index>(dim)]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Points>, Points, 3,
                                                 std::uint32_t>;

/// nanoflann's result-set contract (size, full, worstDist, addPoint) for the k nearest keys within
/// a bound. Candidates with squared distance <= `bound` go to `out` unsorted; when 2k are there
/// they are cut to the k nearest by nth_element and the k-th becomes the bound.
///
/// nanoflann visits a point only when its distance is < worstDist() and a node only when its
/// incrementally summed lower bound is <= worstDist(). Points tied with the k-th (or exactly at
/// the radius) must still be visited, and the node bound is summed in another order than a
/// point's distance, so worstDist() is the bound widened by 2^-12 relative (a descent of depth 30
/// rounds at most ~60 times by 2^-24; 2^-12 is 2^6 times that) and the exact test (<= bound) is
/// done here.
class KeyResults {
 public:
  KeyResults(std::vector<NeighborKey>& out, const std::uint32_t* cloud_index, std::size_t k, float bound)
      : out_(out), cloud_index_(cloud_index), k_(k), full_(2 * k) {
    // Appended, not resized to 2k first: a resize would zero-fill the buffer on every query.
    out_.clear();
    out_.reserve(full_);
    SetBound(bound);
  }
  std::size_t size() const { return out_.size(); }
  bool full() const { return out_.size() >= k_; }
  float worstDist() const { return visit_; }
  bool addPoint(float d, std::uint32_t i) {
    if (d <= bound_) {
      out_.push_back((static_cast<NeighborKey>(std::bit_cast<std::uint32_t>(d)) << 32) | cloud_index_[i]);
      if (out_.size() == full_) {
        Cut();
      } else if (!bounded_ && out_.size() == k_) {  // the first k bound the rest
        bounded_ = true;
        SetBound(std::min(bound_, KeySquared(*std::max_element(
                                      out_.begin(), out_.begin() + static_cast<std::ptrdiff_t>(k_)))));
      }
    }
    return true;
  }
  /// The k nearest of the candidates, ascending, in `out`.
  void Finish() {
    if (out_.size() > k_) Cut();
    std::sort(out_.begin(), out_.end());
  }

 private:
  void Cut() {
    std::nth_element(out_.begin(), out_.begin() + static_cast<std::ptrdiff_t>(k_ - 1), out_.end());
    out_.resize(k_);
    bounded_ = true;
    SetBound(KeySquared(out_[k_ - 1]));
  }
  void SetBound(float bound) {
    bound_ = bound;
    // std::nextafter(w, ∞) for the finite w >= 0 here (its bits + 1), without the library call.
    const float w = bound + bound * 0x1p-12f;
    visit_ = w < std::numeric_limits<float>::infinity()
                 ? std::bit_cast<float>(std::bit_cast<std::uint32_t>(w > 0.0f ? w : 0.0f) + 1u)
                 : w;
  }
  std::vector<NeighborKey>& out_;
  const std::uint32_t* cloud_index_;
  std::size_t k_, full_;
  float bound_ = 0.0f;    ///< [m²] candidates beyond it can no longer be among the k nearest
  float visit_ = 0.0f;    ///< [m²] what nanoflann is told: bound_ widened for its rounding
  bool bounded_ = false;  ///< bound_ <= the k-th nearest candidate's distance
};

}  // namespace neighbor_search_detail

struct NeighborSearch::Impl {
  neighbor_search_detail::Points points;
  std::vector<std::uint32_t> cloud_index;  ///< tree point -> cloud index
  std::unique_ptr<neighbor_search_detail::Tree> tree;
};

NeighborSearch::NeighborSearch(const PointCloud& cloud) : impl_(std::make_unique<Impl>()) {
  if (cloud.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("NeighborSearch: cloud has more than 2^32-1 points");
  impl_->points.xyz.reserve(cloud.size());
  impl_->cloud_index.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.IsValid(i)) {
      impl_->points.xyz.push_back(cloud.points[i]);
      impl_->cloud_index.push_back(static_cast<std::uint32_t>(i));
    }
  if (impl_->points.xyz.empty()) return;
  impl_->tree = std::make_unique<neighbor_search_detail::Tree>(
      3, impl_->points, nanoflann::KDTreeSingleIndexAdaptorParams(kNeighborSearchLeafSize));
}

NeighborSearch::~NeighborSearch() = default;

std::size_t NeighborSearch::size() const { return impl_->points.xyz.size(); }

std::vector<std::uint32_t> NeighborSearch::LeafOrder() const {
  std::vector<std::uint32_t> order;
  if (!impl_->tree) return order;
  order.reserve(impl_->tree->vAcc.size());
  for (std::uint32_t i : impl_->tree->vAcc) order.push_back(impl_->cloud_index[i]);
  return order;
}

void NeighborSearch::Nearest(const Eigen::Vector3f& q, std::size_t k, float max_squared,
                             std::vector<NeighborKey>& out) const {
  out.clear();
  if (!impl_->tree || k == 0 || !q.allFinite() || !(max_squared >= 0.0f)) return;
  k = std::min(k, size());
  neighbor_search_detail::KeyResults results(out, impl_->cloud_index.data(), k, max_squared);
  impl_->tree->findNeighbors(results, q.data(), nanoflann::SearchParams());
  results.Finish();
}

}  // namespace facet::classify::detail
