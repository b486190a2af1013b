// Open3D peer: iterative SegmentPlane (RANSAC), the largest plane removed each time until a plane
// has under 1 % of the valid points (at most 20). Conversion into open3d's cloud is not timed.
#include <open3d/geometry/PointCloud.h>

#include <chrono>
#include <numeric>

#include "method.hpp"

namespace facet::bench {
namespace {

MethodRun IterativeSegmentPlane(const BenchFrame& f) {
  auto cloud = std::make_shared<open3d::geometry::PointCloud>();
  std::vector<std::uint32_t> back;
  for (std::uint32_t i = 0; i < f.cloud.size(); ++i)
    if (f.cloud.IsValid(i)) {
      cloud->points_.push_back(f.cloud.points[i].cast<double>());
      back.push_back(i);
    }
  const std::size_t min_points = std::max<std::size_t>(100, back.size() / 100);
  MethodRun run;
  run.labels.assign(f.cloud.size(), 0);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint32_t plane = 1; plane <= 20 && cloud->points_.size() >= min_points; ++plane) {
    const auto [model, inliers] = cloud->SegmentPlane(0.02, 3, 1000);
    if (inliers.size() < min_points) break;
    std::vector<std::uint8_t> taken(cloud->points_.size(), 0);
    for (std::size_t i : inliers) {
      taken[i] = 1;
      run.labels[back[i]] = plane;
    }
    cloud = cloud->SelectByIndex(inliers, true);
    std::vector<std::uint32_t> kept;
    for (std::size_t i = 0; i < taken.size(); ++i)
      if (!taken[i]) kept.push_back(back[i]);
    back = std::move(kept);
  }
  run.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace

std::vector<Method> Open3dMethods() { return {{"open3d iterative segment_plane", false, true, IterativeSegmentPlane}}; }

}  // namespace facet::bench
