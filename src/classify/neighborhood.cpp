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
  Fetch(initial, bound);
  if (nn_.size() < initial && bound < kNoBound) Fetch(initial, kNoBound);
  hint_k_ = nn_.size() == initial ? initial : 0;
  if (hint_k_ > 0) {
    hint_query_ = query;
    hint_distance_ = Distance(initial);
  }
}

void Neighborhood::ResetFromRow(std::uint32_t self, const std::uint32_t* row, std::size_t others,
                                float complete_squared) {
  query_ = cloud_.points[self];
  summed_ = 1;
  complete_squared_ = complete_squared;
  nn_.resize(others + 1);
  nn_[0] = NeighborKey{self};  // squared distance +0
  for (std::size_t t = 0; t < others; ++t) {
    // nanoflann's L2_Simple_Adaptor: ((dx² + dy²) + dz²), d = query − point, in float (the
    // table's distances are the same bits, so its order is this key order).
    const Eigen::Vector3f& p = cloud_.points[row[t]];
    const float dx = query_.x() - p.x(), dy = query_.y() - p.y(), dz = query_.z() - p.z();
    const float d2 = dx * dx + dy * dy + dz * dz;
    nn_[t + 1] = (static_cast<NeighborKey>(std::bit_cast<std::uint32_t>(d2)) << 32) | row[t];
  }
  // Self goes before the row's duplicates of higher index, after those of lower index (an
  // insertion; the row itself is ascending).
  for (std::size_t t = 1; t <= others && nn_[t] < nn_[t - 1]; ++t) std::swap(nn_[t], nn_[t - 1]);
  hint_k_ = nn_.size();
  hint_query_ = query_;
  hint_distance_ = Distance(nn_.size());
}

void Neighborhood::Fetch(std::size_t k, float max_squared) {
  k = std::min(k, cap_);
  // The prefix sums stay valid when the new list starts with the summed neighbours: both lists are
  // the smallest keys of one total order, so they agree up to an equal key at the same position.
  const NeighborKey last_summed = summed_ > 1 ? nn_[summed_ - 2] : 0;
  if (!FetchFromGrid(k, max_squared)) index_.Nearest(query_, k, max_squared, nn_);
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
