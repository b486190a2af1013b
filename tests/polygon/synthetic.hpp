#pragma once
// Synthetic inputs for the polygon tests: a camera looking at a plane, random blob label grids.
#include <cmath>
#include <random>
#include <vector>

#include "facet/core/plane.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::polygon::testing {

/// A W×H camera (60°×45°) at the origin looking along +z at `plane` (points where the rays hit it
/// in front, NaN elsewhere); intrinsics are set unless `with_intrinsics` is false. `noise_m` adds
/// Gaussian noise along the ray; `lateral_m` adds Gaussian noise across it (x and y), which makes
/// the cloud no pinhole back-projection (the outlines then take their rays from the points).
inline PointCloud PlaneCloud(std::uint32_t w, std::uint32_t h, const Plane& plane, bool with_intrinsics = true,
                             double noise_m = 0.0, std::uint64_t seed = 1, double lateral_m = 0.0) {
  PointCloud cloud = PointCloud::Organized(w, h);
  const CameraIntrinsics k = CameraIntrinsics::FromFieldOfView(w, h, 60.0 * M_PI / 180.0, 45.0 * M_PI / 180.0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u) {
      const Eigen::Vector3d dir = k.RayThroughPixel(u, v);
      const double denom = plane.normal.dot(dir);
      if (std::abs(denom) < 1e-9) continue;
      const double t = -plane.d / denom;
      if (t <= 0) continue;
      Eigen::Vector3d p = t * dir + noise_m * n(rng) * dir.normalized();
      if (lateral_m > 0.0) p += lateral_m * Eigen::Vector3d(n(rng), n(rng), 0.0);
      cloud.points[cloud.Index(u, v)] = p.cast<float>();
    }
  if (with_intrinsics) cloud.intrinsics = k;
  return cloud;
}

/// Random blobs: a union of discs and rectangles labelled 1..labels, with random holes (label 0)
/// punched in, on a W×H grid.
inline std::vector<std::uint32_t> RandomBlobs(std::uint32_t w, std::uint32_t h, std::uint32_t labels,
                                              std::mt19937_64& rng) {
  std::vector<std::uint32_t> grid(static_cast<std::size_t>(w) * h, 0);
  std::uniform_real_distribution<double> uu(0.0, w), vv(0.0, h), rr(1.0, 0.3 * std::min(w, h));
  std::uniform_int_distribution<int> shapes(1, 6), kind(0, 1);
  auto paint = [&](std::uint32_t value) {
    const double cu = uu(rng), cv = vv(rng), r1 = rr(rng), r2 = rr(rng);
    const bool disc = kind(rng) == 0;
    for (std::uint32_t v = 0; v < h; ++v)
      for (std::uint32_t u = 0; u < w; ++u) {
        const double du = u - cu, dv = v - cv;
        const bool in = disc ? du * du + dv * dv <= r1 * r1 : std::abs(du) <= r1 && std::abs(dv) <= 0.5 * r2;
        if (in) grid[static_cast<std::size_t>(v) * w + u] = value;
      }
  };
  for (std::uint32_t l = 1; l <= labels; ++l) {
    const int n = shapes(rng);
    for (int s = 0; s < n; ++s) paint(l);
  }
  const int holes = shapes(rng);
  for (int s = 0; s < holes; ++s) paint(0);
  // Salt: isolated pixels of random labels.
  std::uniform_int_distribution<std::size_t> any(0, grid.size() - 1);
  std::uniform_int_distribution<std::uint32_t> lab(0, labels);
  for (int s = 0; s < 20; ++s) grid[any(rng)] = lab(rng);
  return grid;
}

}  // namespace facet::polygon::testing
