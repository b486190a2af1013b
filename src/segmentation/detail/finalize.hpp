#pragma once
// Steps every segmentation shares: check the input, then turn committed regions into the result.
#include <cstdint>
#include <optional>
#include <vector>

#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/segmentation_result.hpp"

namespace facet::detail {

/// Fills `labels` with 0 for valid and kInvalidLabel for invalid points and returns the valid
/// count in `valid`; returns a status when the input cannot hold a region of more than θ points.
std::optional<SegmentationStatus> PrepareLabels(const PointCloud& cloud, std::size_t theta,
                                                std::vector<std::uint32_t>& labels, std::size_t& valid);

/// An empty result of the given status (labels all 0, every valid point unexplained).
SegmentationResult EmptyResult(const PointCloud& cloud, SegmentationStatus status);

/// Builds the result from `labels` (ids 1..regions.size(), kInvalidLabel, 0) and the moments of
/// each region: planes are sorted by size (largest first) and relabelled; kInvalidLabel -> 0.
/// Regions of at most `theta` points (boundary refinement can shrink a region below the size it
/// was kept for) are dissolved: their points become unexplained.
SegmentationResult Finalize(const PointCloud& cloud, std::vector<std::uint32_t>&& labels,
                            const std::vector<PlaneAccumulator>& regions, std::vector<SharedPoint>&& shared,
                            std::size_t theta);

/// Scratch of Finalize, kept across frames by callers that allocate nothing in steady state.
struct FinalizeScratch {
  std::vector<std::uint32_t> order, new_id, composed;
};
/// The same into `out`, whose plane list keeps its capacity (no allocation once it is large enough).
/// `label_regions`, when given: a label l of `labels` and of `shared` (1..label_regions->size())
/// names region (*label_regions)[l − 1] (1-based) instead of region l, as when MergeRegionPairs
/// relabelled that list instead of the labels: the same result as relabelling `labels` first.
void Finalize(const PointCloud& cloud, std::vector<std::uint32_t>&& labels, const std::vector<PlaneAccumulator>& regions,
              std::vector<SharedPoint>&& shared, std::size_t theta, FinalizeScratch& scratch, SegmentationResult& out,
              const std::vector<std::uint32_t>* label_regions = nullptr);

/// Whether all three coordinates are finite, branch-free: x·0 is NaN exactly for NaN and ±inf.
inline bool IsFinitePoint(const Eigen::Vector3f& p) {
  return p.x() * 0.0f + p.y() * 0.0f + p.z() * 0.0f == 0.0f;
}

/// The sensor origin of the cloud (PCD VIEWPOINT translation).
inline Eigen::Vector3d SensorOrigin(const PointCloud& cloud) { return cloud.sensor_pose.translation; }

}  // namespace facet::detail
