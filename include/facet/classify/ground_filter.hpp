#pragma once
/// \file Ground against non-ground, scored as in the ISPRS filter test (Sithole & Vosselman
/// 2004): type I error (ground points rejected), type II error (non-ground points accepted as
/// ground) and the total error, plus the per-point labels of a cloud whose ground points come as
/// a separate cloud (the layout of `isprs-filtertest-terrain`).
///
/// The classifier's two classes for this task: ground is class 2 (the surface slot) and
/// non-ground is class 1 (the vegetation slot); a point is "ground" when predicted class 2.
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::classify {

constexpr std::uint32_t kGroundClass = 2;
constexpr std::uint32_t kNonGroundClass = 1;

/// kGroundClass for every point of `all` whose (x, y, z) occurs in `ground` (bit-identical
/// floats, matched with multiplicity: a point that occurs twice in both is ground twice),
/// kNonGroundClass for the others. Throws std::invalid_argument naming `ground_name` when a
/// ground point is not in `all` (the two files do not belong together) or is NaN.
std::vector<std::uint32_t> GroundLabels(const PointCloud& all, const PointCloud& ground,
                                        const std::string& ground_name);

struct GroundFilterScores {
  std::uint64_t ground = 0;             ///< true ground points
  std::uint64_t non_ground = 0;         ///< true non-ground points
  std::uint64_t ground_rejected = 0;    ///< ground predicted as anything else (type I)
  std::uint64_t non_ground_accepted = 0;  ///< non-ground predicted as ground (type II)
  double type1 = 0.0;  ///< ground_rejected / ground (0 without ground points)
  double type2 = 0.0;  ///< non_ground_accepted / non_ground (0 without non-ground points)
  double total = 0.0;  ///< (ground_rejected + non_ground_accepted) / all (0 when empty)
};
/// `predicted` and `truth` are class ids per point (same length, else std::invalid_argument);
/// truth other than kGroundClass counts as non-ground, and so does an unclassified prediction.
GroundFilterScores ScoreGroundFilter(const std::vector<std::uint32_t>& predicted,
                                     const std::vector<std::uint32_t>& truth);

}  // namespace facet::classify
