// OpenCV-contrib peer: rgbd::RgbdNormals (FALS) + rgbd::RgbdPlane, a descendant of seed 000, with
// OpenCV's defaults (block 40 px, threshold 0.01 m) and its documented Kinect error model
// (sensor_error_a = 0.0075) on Kinect frames. Normals and planes are timed together.
#include <opencv2/core.hpp>
#include <opencv2/rgbd.hpp>

#include <chrono>

#include "facet/core/intrinsics_estimation.hpp"
#include "method.hpp"

namespace facet::bench {
namespace {

MethodRun RgbdPlane(const BenchFrame& f) {
  const PointCloud& c = f.cloud;
  CameraIntrinsics k;
  if (c.intrinsics) {
    k = *c.intrinsics;
  } else {
    const auto estimate = EstimatePinholeIntrinsics(c);
    if (!estimate) return {{}, 0.0, false};  // not a pinhole image (a tilted laser): no result
    k = estimate->intrinsics;
  }
  cv::Mat points(static_cast<int>(c.height), static_cast<int>(c.width), CV_32FC3);
  for (std::uint32_t v = 0; v < c.height; ++v)
    for (std::uint32_t u = 0; u < c.width; ++u) {
      const Eigen::Vector3f& p = c.points[static_cast<std::size_t>(v) * c.width + u];
      points.at<cv::Vec3f>(static_cast<int>(v), static_cast<int>(u)) = cv::Vec3f(p.x(), p.y(), p.z());
    }
  const cv::Matx33f K(static_cast<float>(k.fx), 0, static_cast<float>(k.cx), 0, static_cast<float>(k.fy),
                      static_cast<float>(k.cy), 0, 0, 1);
  const double error_a = f.sensor == "kinect" ? 0.0075 : 0.0;
  MethodRun run;
  const auto t0 = std::chrono::steady_clock::now();
  cv::rgbd::RgbdNormals normals_of(points.rows, points.cols, CV_32F, K, 5, cv::rgbd::RgbdNormals::RGBD_NORMALS_METHOD_FALS);
  cv::Mat normals;
  normals_of(points, normals);
  cv::rgbd::RgbdPlane planes(cv::rgbd::RgbdPlane::RGBD_PLANE_METHOD_DEFAULT, 40, 1600, 0.01, error_a);
  cv::Mat mask;
  std::vector<cv::Vec4f> coefficients;
  planes(points, normals, mask, coefficients);
  run.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  run.labels.assign(c.size(), 0);
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const unsigned char l = mask.at<unsigned char>(v, u);
      if (l != 255) run.labels[static_cast<std::size_t>(v) * c.width + static_cast<std::size_t>(u)] = l + 1u;
    }
  return run;
}

}  // namespace

std::vector<Method> OpencvMethods() { return {{"opencv rgbd::RgbdPlane+normals", true, false, RgbdPlane}}; }

}  // namespace facet::bench
