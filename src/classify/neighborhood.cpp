#include "detail/neighborhood.hpp"

#include <algorithm>
#include <cmath>

namespace facet::classify::detail {

void Neighborhood::Reset(const Eigen::Vector3f& query, std::size_t initial) {
  query_ = query;
  Fetch(std::min(initial, cap_));
}

void Neighborhood::Fetch(std::size_t k) {
  tree_.Nearest(query_, k, nn_);
  // A larger query may order ties differently: the prefix moments start over.
  moments_ = PlaneAccumulator(query_.cast<double>());
  count_ = 0;
  sum_distance_ = 0.0;
}

std::size_t Neighborhood::Ensure(std::size_t k) {
  k = std::min(k, cap_);
  if (nn_.size() < k) Fetch(std::max(k, std::min(cap_, 2 * nn_.size())));
  return nn_.size();
}

std::size_t Neighborhood::CountWithin(double radius) {
  const auto squared = static_cast<float>(radius * radius);
  auto count = [&] {
    return static_cast<std::size_t>(
        std::upper_bound(nn_.begin(), nn_.end(), squared,
                         [](float s, const search::Neighbor& n) { return s < n.squared_distance; }) -
        nn_.begin());
  };
  std::size_t n = count();
  while (n == nn_.size() && nn_.size() < cap_) {
    // Guess how many lie within `radius` from the density seen so far (surface-like growth).
    const double r_last = std::sqrt(static_cast<double>(nn_.back().squared_distance));
    const double ratio = r_last > 0 ? radius / r_last : 2.0;
    const double guess = 1.5 * static_cast<double>(nn_.size()) * std::min(ratio * ratio, 1e6);
    Fetch(std::min(cap_, std::max(2 * nn_.size(), static_cast<std::size_t>(guess))));
    n = count();
  }
  return n;
}

double Neighborhood::Distance(std::size_t k) const {
  return std::sqrt(static_cast<double>(nn_[k - 1].squared_distance));
}

const PlaneAccumulator& Neighborhood::Moments(std::size_t k) {
  while (count_ < k) {
    const auto& n = nn_[count_++];
    moments_.Add(cloud_.points[n.index].cast<double>());
    sum_distance_ += std::sqrt(static_cast<double>(n.squared_distance));
  }
  while (count_ > k) {
    const auto& n = nn_[--count_];
    moments_.Remove(cloud_.points[n.index].cast<double>());
    sum_distance_ -= std::sqrt(static_cast<double>(n.squared_distance));
  }
  return moments_;
}

}  // namespace facet::classify::detail
