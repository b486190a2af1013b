#include "detail/neighborhood.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <utility>

namespace facet::classify::detail {

void Neighborhood::Reset(const Eigen::Vector3f& query, std::size_t initial) {
  initial = std::min(initial, cap_);
  constexpr float kNoBound = std::numeric_limits<float>::infinity();
  float bound = kNoBound;
  if (hint_k_ >= initial && initial > 0) {
    // The previous query's hint_k_ >= `initial` nearest lie within r + |query − previous| of this
    // one, so its `initial`-th nearest does too (a margin of 1e-5 covers the float rounding of the
    // distances). Only a hint: a bound too tight is noticed (fewer found) and searched again.
    const double r = hint_distance_ + (query - hint_query_).cast<double>().norm();
    bound = static_cast<float>(r * r * (1.0 + 1e-5));
  }
  query_ = query;
  summed_ = 1;  // sums about the new query
  batch_ready_ = false;
  Fetch(initial, bound);
  if (nn_.size() < initial && bound < kNoBound) Fetch(initial, kNoBound);
  hint_k_ = nn_.size() == initial ? initial : 0;
  if (hint_k_ > 0) {
    hint_query_ = query;
    hint_distance_ = Distance(initial);
  }
}

void Neighborhood::Fetch(std::size_t k, float max_squared) {
  k = std::min(k, cap_);
  // The prefix sums stay valid when the new list starts with the summed neighbours: both lists are
  // the smallest keys of one total order, so they agree up to an equal key at the same position.
  const NeighborKey last_summed = summed_ > 1 ? nn_[summed_ - 2] : 0;
  if (!FetchFromBatch(k, max_squared) && !FetchFromGrid(k, max_squared))
    index_.Nearest(query_, k, max_squared, nn_);
  // Fewer than asked: every point within the bound is here.
  complete_squared_ = nn_.size() < k ? max_squared : -1.0f;
  if (summed_ > 1 && !(nn_.size() + 1 >= summed_ && nn_[summed_ - 2] == last_summed)) summed_ = 1;
}

bool Neighborhood::FetchFromGrid(std::size_t k, float max_squared) {
  nn_.clear();
  if (grid_ == nullptr || k == 0 || !std::isfinite(max_squared)) return false;
  if (!grid_->Within(query_, max_squared, grid_rows_, nn_)) return false;
  // Every indexed point within the bound, keyed as NeighborSearch's (the same squared-distance
  // bits, the same cloud indices): its k smallest keys are the tree search's answer.
  if (nn_.size() > k) {
    std::nth_element(nn_.begin(), nn_.begin() + static_cast<std::ptrdiff_t>(k - 1), nn_.end());
    nn_.resize(k);
  }
  std::sort(nn_.begin(), nn_.end());
  return true;
}

bool Neighborhood::FetchFromBatch(std::size_t k, float max_squared) {
  nn_.clear();
  if (batch_ == nullptr || k == 0 || !(max_squared >= 0.0f)) return false;
  if (!batch_ready_) {
    batch_ready_ = true;
    batch_safe_ = batch_->SafeSquared(query_);
    batch_offset_ = batch_->offset_m();
  }
  if (!(batch_safe_ >= 0.0f)) return false;
  // Every indexed point with d² <= batch_safe_ is a candidate: the candidates within
  // min(bound, batch_safe_) are the tree's, and their k smallest keys its answer when there are k of
  // them (or when the bound itself is within batch_safe_, all of them).
  const float bound = std::min(max_squared, batch_safe_);
  // Only the candidates near enough to the batch's centre can be within the bound.
  const std::size_t reach = batch_->Reach(std::sqrt(static_cast<double>(bound)), batch_offset_);
  if (batch_pick_.size() < reach) batch_pick_.resize(reach);
  std::size_t n = batch_->Within(query_, bound, reach, batch_pick_.data());
  if (n < k && max_squared > batch_safe_) return false;
  const auto first = batch_pick_.begin();
  if (n > k) {
    std::nth_element(first, first + static_cast<std::ptrdiff_t>(k - 1),
                     first + static_cast<std::ptrdiff_t>(n));
    n = k;
  }
  std::sort(first, first + static_cast<std::ptrdiff_t>(n));
  nn_.assign(first, first + static_cast<std::ptrdiff_t>(n));
  return true;
}

std::size_t Neighborhood::Ensure(std::size_t k) {
  k = std::min(k, cap_);
  if (nn_.size() < k && complete_squared_ < std::numeric_limits<float>::infinity())
    Fetch(std::max(k, std::min(cap_, 2 * nn_.size())), std::numeric_limits<float>::infinity());
  return nn_.size();
}

std::size_t Neighborhood::CountWithin(double radius) {
  auto squared = static_cast<float>(radius * radius);
  if (!(squared >= 0.0f)) squared = std::numeric_limits<float>::infinity();  // NaN: no bound
  const auto n =
      static_cast<std::size_t>(std::upper_bound(nn_.begin(), nn_.end(), KeyBound(squared)) - nn_.begin());
  // All within `radius` are here unless the last cached one is within it too (more may follow).
  if (n < nn_.size() || nn_.size() >= cap_ || squared <= complete_squared_) return n;
  Fetch(cap_, squared);
  return nn_.size();
}

double Neighborhood::Distance(std::size_t k) const {
  return std::sqrt(static_cast<double>(KeySquared(nn_[k - 1])));
}

const Neighborhood::Prefix& Neighborhood::Sums(std::size_t k) {
  // PlaneAccumulator::Add's sums about the query, in neighbour order.
  const Eigen::Vector3d origin = query_.cast<double>();
  for (; summed_ <= k; ++summed_) {
    const NeighborKey n = nn_[summed_ - 1];
    const Eigen::Vector3d q = cloud_.points[KeyIndex(n)].cast<double>() - origin;
    Prefix p = prefix_[summed_ - 1];
    p.sum += q;
    p.xx += q.x() * q.x();
    p.xy += q.x() * q.y();
    p.xz += q.x() * q.z();
    p.yy += q.y() * q.y();
    p.yz += q.y() * q.z();
    p.zz += q.z() * q.z();
    p.distance += std::sqrt(static_cast<double>(KeySquared(n)));
    prefix_[summed_] = p;
  }
  return prefix_[k];
}

PlaneAccumulator Neighborhood::Moments(std::size_t k) {
  const Prefix& p = Sums(k);
  Eigen::Matrix3d sq;
  sq << p.xx, p.xy, p.xz, p.xy, p.yy, p.yz, p.xz, p.yz, p.zz;
  return PlaneAccumulator::FromSums(query_.cast<double>(), k, p.sum, sq);
}

}  // namespace facet::classify::detail
