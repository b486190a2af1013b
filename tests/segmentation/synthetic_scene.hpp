#pragma once
// Organized range images of box-shaped rooms rendered inside the tests, with per-pixel truth.
#include <cstdint>
#include <random>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/noise_model.hpp"
#include "facet/segmentation/segmentation_result.hpp"

namespace facet::testing {

/// A bounded axis-aligned rectangle: coordinate `axis` == value, the other two within bounds.
struct Rect {
  int axis = 2;
  double value = 0.0;
  double lo[2] = {0, 0};  ///< bounds of the two other axes, in increasing axis order
  double hi[2] = {0, 0};
};

struct SyntheticFrame {
  PointCloud cloud;
  std::vector<std::uint32_t> truth;  ///< 0 = no surface / invalid, k = rects[k-1]
};

/// Pinhole camera at the origin looking along +z (x right, y down), horizontal field of view
/// `hfov_rad`; range noise σ(r) along the ray, `outlier_fraction` of the pixels replaced by
/// uniform random depths, `dropout_fraction` set to NaN.
SyntheticFrame Render(const std::vector<Rect>& rects, std::uint32_t width, std::uint32_t height,
                      double hfov_rad, const RangeNoiseModel& noise, double outlier_fraction,
                      double dropout_fraction, std::uint64_t seed);

/// A room corner: back wall (at 4 m·scale), left wall, floor, and a box (front face and top).
std::vector<Rect> RoomWithBox(double scale = 1.0);

/// Overlap of the best matching plane for each truth label: returns, per truth label with at
/// least `min_points`, min(|T∩P|/|T|, |T∩P|/|P|) for the plane P maximising |T∩P|.
std::vector<double> BestOverlaps(const std::vector<std::uint32_t>& truth, const SegmentationResult& result,
                                 std::size_t min_points);

}  // namespace facet::testing
