#include "facet/core/intrinsics_estimation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "facet/core/camera_fit.hpp"

namespace facet {

std::optional<PinholeEstimate> EstimatePinholeIntrinsics(const PointCloud& cloud,
                                                         const PinholeEstimationConfig& config) {
  CameraFitConfig fit_config;
  fit_config.radial = false;
  fit_config.max_rms_px = std::numeric_limits<double>::infinity();  // checked per axis below
  fit_config.min_samples = std::max<std::size_t>(config.min_points, 3);
  fit_config.use_given = false;
  fit_config.use_sensor_pose = false;
  fit_config.robust = true;
  const CameraFit fit = FitCameraModel(cloud, fit_config);
  if (fit.status != CameraFitStatus::kFitted || !(fit.intrinsics.fx > 0.0) || !(fit.intrinsics.fy > 0.0))
    return std::nullopt;
  PinholeEstimate e;
  e.intrinsics = fit.intrinsics;
  e.rms_px = fit.rms_px / std::sqrt(2.0);  // FitCameraModel's rms_px is over du² + dv²
  e.points = fit.samples;
  if (!(e.rms_px <= config.max_rms_px)) return std::nullopt;
  return e;
}

}  // namespace facet
