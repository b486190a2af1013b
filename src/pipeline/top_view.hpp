#pragma once
// A picture of a labelled map seen from above (orthographic along the up axis).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/io/label_image.hpp"

namespace facet::pipeline::detail {

struct TopViewConfig {
  std::uint32_t max_side_px = 900;  ///< [px], >= 16: the longer side at most
  std::uint32_t min_side_px = 600;  ///< [px]: coarser pictures are enlarged (whole pixel blocks) to about this
  double min_pixel_m = 0.04;        ///< [m], > 0: pixels no smaller (about two map voxels, no gaps)
  /// [-]: a floor-plan cut — points above this fraction of the height range (robust: 0.5 % to
  /// 99.5 % quantiles) are left out, so that a ceiling does not hide the room below it.
  double cut_fraction = 0.85;
};

/// Each pixel shows the label colour (io::LabelColour) of the highest point below the cut above
/// it; black where none is. Bounds are the 0.5 % and 99.5 % quantiles, so stray points do not
/// shrink the picture. Empty image for a cloud without valid points.
io::RgbImage RenderTopView(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                           const Eigen::Vector3d& up, const TopViewConfig& config = {});

}  // namespace facet::pipeline::detail
