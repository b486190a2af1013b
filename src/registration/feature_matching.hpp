#pragma once
// Private to the registration module: keypoints, descriptors and ratio-test matches on two
// amplitude images (OpenCV inside feature_matching.cpp only; nothing of it in this interface).
#include <cstddef>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/registration/features.hpp"

namespace facet::registration::detail {

/// One ratio-test match: pixel positions (column u, row v) in the source and target images.
struct PixelMatch {
  float source_u = 0, source_v = 0;
  float target_u = 0, target_v = 0;
};

struct ImageMatches {
  std::size_t source_keypoints = 0, target_keypoints = 0;
  std::vector<PixelMatch> matches;
};

/// Both clouds must be organized with one intensity per point (checked by the caller).
ImageMatches MatchAmplitudeImages(const PointCloud& source, const PointCloud& target,
                                  const FeatureOdometryConfig& config);

}  // namespace facet::registration::detail
