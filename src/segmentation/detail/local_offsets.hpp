#pragma once
// The local-offset test after growing (LocalOffsetConfig, facet/segmentation/region_growing.hpp):
// release the parts of a region that sit off its plane by more than its noise allows, so that they
// can be grown into regions of their own, and give back what no new region took.
#include <cstdint>
#include <vector>

#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "region_grower.hpp"

namespace facet::detail {

/// A point taken from its region by ReleaseLocalOffsets.
struct ReleasedPoint {
  std::uint32_t index;  ///< the point
  std::uint32_t owner;  ///< its region before (1-based id)
};

/// z_α = Φ⁻¹(1 − α / (2n)): the two-sided N(0, 1) quantile with a chance α of any of n tests
/// exceeding it (Bonferroni). α in (0, 1), n >= 1.
double BonferroniQuantile(double alpha, std::size_t n);

/// Organized clouds, noise-aware `rule`: flags (|Z| > z_α·s_Z, see LocalOffsetConfig) and releases
/// the offset parts of every region of more than 2·min_points points (labels set to 0, moments
/// updated) and appends them to `released`. Parts of at most min_points points are not released. Does nothing
/// when the test is off, the cloud is unorganized or the rule is not noise-aware.
void ReleaseLocalOffsets(const PointCloud& cloud, std::vector<std::uint32_t>& labels,
                         std::vector<PlaneAccumulator>& regions, const GrowRule& rule,
                         const LocalOffsetConfig& config, std::size_t min_points,
                         std::vector<ReleasedPoint>& released);

/// Released points that are still free (label 0) rejoin their former region. Returns how many.
std::size_t ReturnUnclaimed(const PointCloud& cloud, std::vector<std::uint32_t>& labels,
                            std::vector<PlaneAccumulator>& regions,
                            const std::vector<ReleasedPoint>& released);

/// Rounds of SplitLocalOffsets at most: a part grown again may itself hold an offset part (a
/// table's front and side faces, released together where they meet).
inline constexpr int kLocalOffsetRounds = 3;

/// The test, then `regrow(released)` (grows new regions from the released points), the return of
/// what they did not take, and `refine()` (coplanar merge and boundary passes), repeated while a
/// round leaves more regions than it started with (at most kLocalOffsetRounds).
template <class Regrow, class Refine>
void SplitLocalOffsets(const PointCloud& cloud, std::vector<std::uint32_t>& labels,
                       std::vector<PlaneAccumulator>& regions, const GrowRule& rule,
                       const LocalOffsetConfig& config, std::size_t min_points, Regrow&& regrow,
                       Refine&& refine) {
  std::vector<ReleasedPoint> released;
  for (int round = 0; round < kLocalOffsetRounds; ++round) {
    released.clear();
    ReleaseLocalOffsets(cloud, labels, regions, rule, config, min_points, released);
    if (released.empty()) return;
    const std::size_t before = regions.size();
    regrow(released);
    ReturnUnclaimed(cloud, labels, regions, released);
    if (regions.size() == before) return;
    refine();
    if (regions.size() <= before) return;
  }
}

}  // namespace facet::detail
