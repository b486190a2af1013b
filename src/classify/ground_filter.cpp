#include "facet/classify/ground_filter.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <tuple>

namespace facet::classify {
namespace {

using BitsKey = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>;

BitsKey BitsOf(const Eigen::Vector3f& p) {
  return {std::bit_cast<std::uint32_t>(p.x()), std::bit_cast<std::uint32_t>(p.y()),
          std::bit_cast<std::uint32_t>(p.z())};
}

}  // namespace

std::vector<std::uint32_t> GroundLabels(const PointCloud& all, const PointCloud& ground,
                                        const std::string& ground_name) {
  // Sorted (coordinates, index) of every point of `all`; each ground point takes the first
  // unused match, so duplicates are matched with multiplicity.
  std::vector<std::pair<BitsKey, std::uint32_t>> sorted(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) sorted[i] = {BitsOf(all.points[i]), static_cast<std::uint32_t>(i)};
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::uint32_t> labels(all.size(), kNonGroundClass);
  for (std::size_t g = 0; g < ground.size(); ++g) {
    if (!ground.points[g].allFinite())
      throw std::invalid_argument(ground_name + ": ground point " + std::to_string(g) + " is not finite");
    const BitsKey key = BitsOf(ground.points[g]);
    auto it = std::lower_bound(sorted.begin(), sorted.end(), std::make_pair(key, std::uint32_t{0}));
    while (it != sorted.end() && it->first == key && labels[it->second] == kGroundClass) ++it;
    if (it == sorted.end() || it->first != key)
      throw std::invalid_argument(ground_name + ": ground point " + std::to_string(g) +
                                  " is not in the full cloud (or occurs there fewer times)");
    labels[it->second] = kGroundClass;
  }
  return labels;
}

GroundFilterScores ScoreGroundFilter(const std::vector<std::uint32_t>& predicted,
                                     const std::vector<std::uint32_t>& truth) {
  if (predicted.size() != truth.size())
    throw std::invalid_argument("ScoreGroundFilter: " + std::to_string(predicted.size()) + " predictions for " +
                                std::to_string(truth.size()) + " labels");
  GroundFilterScores s;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const bool is_ground = truth[i] == kGroundClass;
    const bool said_ground = predicted[i] == kGroundClass;
    if (is_ground) {
      ++s.ground;
      if (!said_ground) ++s.ground_rejected;
    } else {
      ++s.non_ground;
      if (said_ground) ++s.non_ground_accepted;
    }
  }
  const auto ratio = [](std::uint64_t a, std::uint64_t b) {
    return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
  };
  s.type1 = ratio(s.ground_rejected, s.ground);
  s.type2 = ratio(s.non_ground_accepted, s.non_ground);
  s.total = ratio(s.ground_rejected + s.non_ground_accepted, s.ground + s.non_ground);
  return s;
}

}  // namespace facet::classify
