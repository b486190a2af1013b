#include "facet/core/camera_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace facet {
namespace {

struct Sample {
  double u, v, a, b;  ///< pixel, and x/z, y/z in the camera frame
};

constexpr std::size_t kNoSample = static_cast<std::size_t>(-1);

struct Samples {
  std::vector<Sample> list;
  std::vector<std::size_t> at;  ///< robust: the sample of each grid node (row-major), or kNoSample
  std::size_t columns = 0, rows = 0;
  double step_u = 1.0, step_v = 1.0;  ///< [px] between grid nodes
};

// The valid pixels on the config's grid, in the camera frame R^T·(p − t). A sample at z <= 0 ends
// the collection (not a forward-looking camera), or with `robust` is left out.
CameraFitStatus Collect(const PointCloud& cloud, const Pose3& T_frame_camera, const CameraFitConfig& config,
                        Samples& samples) {
  const std::uint32_t w = cloud.width, h = cloud.height;
  const std::uint32_t su = config.grid_columns == 0 ? 1 : std::max<std::uint32_t>(1, w / config.grid_columns);
  const std::uint32_t sv = config.grid_rows == 0 ? 1 : std::max<std::uint32_t>(1, h / config.grid_rows);
  const Eigen::Matrix3d rt = T_frame_camera.rotation.toRotationMatrix().transpose();
  const Eigen::Vector3d& origin = T_frame_camera.translation;
  samples = Samples{};
  samples.step_u = su, samples.step_v = sv;
  samples.columns = (w - su / 2 + su - 1) / su;
  samples.rows = (h - sv / 2 + sv - 1) / sv;
  for (std::uint32_t v = sv / 2; v < h; v += sv)
    for (std::uint32_t u = su / 2; u < w; u += su) {
      const std::size_t i = cloud.Index(u, v);
      std::size_t k = kNoSample;
      if (cloud.IsValid(i)) {
        const Eigen::Vector3d q = rt * (cloud.points[i].cast<double>() - origin);
        if (q.z() > 0.0) {
          k = samples.list.size();
          samples.list.push_back({double(u), double(v), q.x() / q.z(), q.y() / q.z()});
        } else if (!config.robust) {
          return CameraFitStatus::kBehindCamera;
        }
      }
      if (config.robust) samples.at.push_back(k);
    }
  return samples.list.empty() ? CameraFitStatus::kTooFewSamples : CameraFitStatus::kFitted;
}

double MedianOf(std::vector<double> values) {  // the upper median; NaN for none
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The robust start (header): f = median of Δu / Δa over horizontal grid neighbours (Δv / Δb
// vertically), c = median of u − f·a; no radial terms. False when a median is 0 or not finite.
bool MedianStart(const Samples& samples, CameraFit& fit) {
  std::vector<double> fu, fv;
  for (std::size_t r = 0; r < samples.rows; ++r)
    for (std::size_t c = 0; c < samples.columns; ++c) {
      const std::size_t k = samples.at[r * samples.columns + c];
      if (k == kNoSample) continue;
      const Sample& s = samples.list[k];
      if (c + 1 < samples.columns && samples.at[r * samples.columns + c + 1] != kNoSample)
        fu.push_back(samples.step_u / (samples.list[samples.at[r * samples.columns + c + 1]].a - s.a));
      if (r + 1 < samples.rows && samples.at[(r + 1) * samples.columns + c] != kNoSample)
        fv.push_back(samples.step_v / (samples.list[samples.at[(r + 1) * samples.columns + c]].b - s.b));
    }
  CameraIntrinsics& k = fit.intrinsics;
  k.fx = MedianOf(fu), k.fy = MedianOf(fv);
  fit.gx = fit.hx = fit.gy = fit.hy = 0.0;
  if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || k.fx == 0.0 || k.fy == 0.0) return false;
  std::vector<double> cu, cv;
  for (const Sample& s : samples.list) {
    cu.push_back(s.u - k.fx * s.a);
    cv.push_back(s.v - k.fy * s.b);
  }
  k.cx = MedianOf(cu), k.cy = MedianOf(cv);
  return std::isfinite(k.cx) && std::isfinite(k.cy);
}

// One robust round: into `kept` the samples whose max(|du|, |dv|) under `fit` is within
// max(1 px, 3 × its median); false (with status and reason) when fewer than 90 % remain.
bool KeepNearModel(const std::vector<Sample>& all, CameraFit& fit, std::vector<Sample>& kept) {
  std::vector<double> residual(all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    double u = 0.0, v = 0.0;
    fit.Project(Eigen::Vector3d(all[k].a, all[k].b, 1.0), u, v);
    residual[k] = std::max(std::abs(all[k].u - u), std::abs(all[k].v - v));
  }
  const double limit = std::max(1.0, 3.0 * MedianOf(residual));
  kept.clear();
  for (std::size_t k = 0; k < all.size(); ++k)
    if (residual[k] <= limit) kept.push_back(all[k]);
  fit.trimmed = all.size() - kept.size();
  if (10 * kept.size() >= 9 * all.size()) return true;
  fit.status = CameraFitStatus::kResidualTooLarge;
  fit.reason = std::to_string(kept.size()) + " of " + std::to_string(all.size()) + " samples within " +
               std::to_string(limit) + " px of the camera model, fewer than 90 %";
  return false;
}

// Least squares of pixel = f·r + g·r·s + h·r·s² + c (s = r², the radial terms only when `radial`)
// about the samples' means: f, g, h from the centred normal equations, c = mean(pixel) − ….
// False when singular.
template <class Pixel, class Ratio>
bool FitAxis(const std::vector<Sample>& samples, bool radial, Pixel pixel, Ratio ratio, double& f, double& g,
             double& h, double& c) {
  const double n = double(samples.size());
  auto regressors = [&](const Sample& s) {
    const double r = ratio(s), r2 = s.a * s.a + s.b * s.b;
    return Eigen::Vector3d(r, r * r2, r * r2 * r2);
  };
  double mp = 0.0;
  Eigen::Vector3d mr = Eigen::Vector3d::Zero();
  for (const Sample& s : samples) {
    mp += pixel(s);
    if (radial)
      mr += regressors(s);
    else
      mr.x() += ratio(s);
  }
  mp /= n;
  mr /= n;
  if (!radial) {  // the 1×1 case in closed form
    double srr = 0.0, srp = 0.0;
    for (const Sample& s : samples) {
      srr += (ratio(s) - mr.x()) * (ratio(s) - mr.x());
      srp += (ratio(s) - mr.x()) * (pixel(s) - mp);
    }
    if (!(srr > 0.0)) return false;
    f = srp / srr, g = 0.0, h = 0.0;
    c = mp - f * mr.x();
    return std::isfinite(f) && std::isfinite(c);
  }
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const Sample& s : samples) {
    const Eigen::Vector3d d = regressors(s) - mr;
    A.noalias() += d * d.transpose();
    rhs += (pixel(s) - mp) * d;
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::Vector3d x = ldlt.solve(rhs);
  if (!x.allFinite() || !(x.x() != 0.0)) return false;
  f = x.x(), g = x.y(), h = x.z();
  c = mp - x.dot(mr);
  return std::isfinite(c);
}

// rms_px and max_px of `fit` over the samples; the status from the limits.
void Measure(const std::vector<Sample>& samples, const CameraFitConfig& config, CameraFit& fit) {
  double sq = 0.0, worst = 0.0;
  for (const Sample& s : samples) {
    double u = 0.0, v = 0.0;
    fit.Project(Eigen::Vector3d(s.a, s.b, 1.0), u, v);
    const double du = std::abs(u - s.u), dv = std::abs(v - s.v);
    sq += du * du + dv * dv;
    worst = std::max({worst, du, dv});
  }
  fit.samples = samples.size();
  fit.rms_px = std::sqrt(sq / double(samples.size()));
  fit.max_px = worst;
  if (!(fit.rms_px <= config.max_rms_px) || !(fit.max_px <= config.max_abs_px)) {
    fit.reason = "the pixels fit the camera model to " + std::to_string(fit.rms_px) + " px RMS (worst " +
                 std::to_string(fit.max_px) + " px), more than the limits " +
                 std::to_string(config.max_rms_px) + " / " + std::to_string(config.max_abs_px) +
                 " px: not a central projection with " +
                 (config.radial ? "radial distortion" : "no distortion");
    fit.status = CameraFitStatus::kResidualTooLarge;
  }
}

// The pinhole (+ radial) least squares of both axes on `samples`; false when singular.
bool FitAxes(const std::vector<Sample>& samples, bool radial, CameraFit& fit) {
  CameraIntrinsics& k = fit.intrinsics;
  return FitAxis(
             samples, radial, [](const Sample& s) { return s.u; }, [](const Sample& s) { return s.a; }, k.fx,
             fit.gx, fit.hx, k.cx) &&
         FitAxis(
             samples, radial, [](const Sample& s) { return s.v; }, [](const Sample& s) { return s.b; }, k.fy,
             fit.gy, fit.hy, k.cy);
}

// The cloud's intrinsics (when usable), else the fit, in the frame of `T_frame_camera`.
CameraFit FitIn(const PointCloud& cloud, const Pose3& T_frame_camera, const CameraFitConfig& config) {
  CameraFit fit;
  fit.T_frame_camera = T_frame_camera;
  Samples collected;
  fit.status = Collect(cloud, T_frame_camera, config, collected);
  const std::vector<Sample>& samples = collected.list;
  if (fit.status == CameraFitStatus::kBehindCamera) {
    fit.reason = "a pixel lies at z <= 0 in the camera frame: not a forward-looking camera";
    return fit;
  }
  auto too_few = [&](std::size_t n) {
    fit.status = CameraFitStatus::kTooFewSamples;
    fit.reason = std::to_string(n) + " valid samples, fewer than " + std::to_string(config.min_samples);
    return fit;
  };
  if (fit.status == CameraFitStatus::kTooFewSamples) return too_few(samples.size());
  std::vector<Sample> kept;
  const auto& given = cloud.intrinsics;
  if (config.use_given && given && given->width == cloud.width && given->height == cloud.height &&
      std::isfinite(given->fx) && std::isfinite(given->fy) && given->fx != 0.0 && given->fy != 0.0) {
    CameraFit g = fit;
    g.status = CameraFitStatus::kGiven;
    g.intrinsics = *given;
    g.gx = given->fx * given->k1, g.hx = given->fx * given->k2;
    g.gy = given->fy * given->k1, g.hy = given->fy * given->k2;
    g.full_brown = given->k3 != 0.0 || given->p1 != 0.0 || given->p2 != 0.0;
    if (!config.robust || KeepNearModel(samples, g, kept)) Measure(config.robust ? kept : samples, config, g);
    if (g.ok()) return g;
  }
  if (samples.size() < config.min_samples) return too_few(samples.size());
  fit.intrinsics = CameraIntrinsics{};
  fit.intrinsics.width = cloud.width;
  fit.intrinsics.height = cloud.height;
  auto singular = [&] {
    fit.status = CameraFitStatus::kSingular;
    fit.reason = "the pixels span no image area (singular fit)";
    return fit;
  };
  if (!config.robust) {
    if (!FitAxes(samples, config.radial, fit)) return singular();
    fit.status = CameraFitStatus::kFitted;
    Measure(samples, config, fit);
    return fit;
  }
  if (!MedianStart(collected, fit)) return singular();
  for (int round = 0; round < 3; ++round) {  // the robust rounds (header)
    if (!KeepNearModel(samples, fit, kept)) return fit;
    if (kept.size() < config.min_samples) return too_few(kept.size());
    if (!FitAxes(kept, config.radial, fit)) return singular();
  }
  fit.status = CameraFitStatus::kFitted;
  Measure(kept, config, fit);
  return fit;
}

}  // namespace

void Validate(const CameraFitConfig& config) {
  auto fail = [](const std::string& field, double value) {
    throw std::invalid_argument("CameraFitConfig." + field + " = " + std::to_string(value) +
                                " is out of range");
  };
  if (!(config.max_rms_px > 0.0)) fail("max_rms_px", config.max_rms_px);
  if (!(config.max_abs_px > 0.0)) fail("max_abs_px", config.max_abs_px);
  if (config.min_samples < (config.radial ? 5u : 3u)) fail("min_samples", double(config.min_samples));
}

const char* ToString(CameraFitStatus status) {
  switch (status) {
    case CameraFitStatus::kGiven:
      return "given";
    case CameraFitStatus::kFitted:
      return "fitted";
    case CameraFitStatus::kNotOrganized:
      return "not_organized";
    case CameraFitStatus::kTooFewSamples:
      return "too_few_samples";
    case CameraFitStatus::kBehindCamera:
      return "behind_camera";
    case CameraFitStatus::kSingular:
      return "singular";
    case CameraFitStatus::kResidualTooLarge:
      return "residual_too_large";
  }
  return "unknown";
}

void CameraFit::ProjectBrown(const Eigen::Vector3d& q, double& u, double& v) const {
  const Eigen::Vector2d d = intrinsics.Distort(Eigen::Vector2d(q.x() / q.z(), q.y() / q.z()));
  u = intrinsics.fx * d.x() + intrinsics.cx;
  v = intrinsics.fy * d.y() + intrinsics.cy;
}

CameraFit FitCameraModel(const PointCloud& cloud, const CameraFitConfig& config) {
  Validate(config);
  if (!cloud.organized() || cloud.width == 0 ||
      static_cast<std::size_t>(cloud.width) * cloud.height != cloud.points.size()) {
    CameraFit fit;
    fit.status = CameraFitStatus::kNotOrganized;
    fit.reason = "the cloud is not organized (width " + std::to_string(cloud.width) + ", height " +
                 std::to_string(cloud.height) + ", " + std::to_string(cloud.points.size()) + " points)";
    return fit;
  }
  if (!config.use_sensor_pose) return FitIn(cloud, Pose3{}, config);
  CameraFit in_sensor = FitIn(cloud, cloud.sensor_pose, config);
  if (in_sensor.ok() || !config.try_own_axes || cloud.sensor_pose.rotation.toRotationMatrix().isIdentity())
    return in_sensor;
  // A VIEWPOINT that is not the camera's (the PCL grabber's PCD files carry a half turn about x over
  // points in the camera frame): the cloud's own axes about the sensor origin, when they fit.
  Pose3 axes;
  axes.translation = cloud.sensor_pose.translation;
  CameraFit in_axes = FitIn(cloud, axes, config);
  return in_axes.ok() ? in_axes : in_sensor;
}

}  // namespace facet
