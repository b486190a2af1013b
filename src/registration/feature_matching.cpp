// Amplitude images to 8 bits, keypoints + descriptors (ORB, AKAZE or SIFT), Lowe's ratio test.
#include "feature_matching.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace facet::registration::detail {
namespace {

struct AmplitudeImage {
  cv::Mat gray;  // CV_8U
  cv::Mat mask;  // CV_8U, 255 where keypoints may lie
};

// Valid pixels scaled so that the white_quantile of their amplitudes is 255; invalid pixels 0.
// The mask is the valid set eroded by invalid_margin_px (and the image border).
AmplitudeImage ToImage(const PointCloud& cloud, const FeatureOdometryConfig& config) {
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  AmplitudeImage img{cv::Mat::zeros(h, w, CV_8U), cv::Mat::zeros(h, w, CV_8U)};
  std::vector<float> valid;
  valid.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.IsValid(i) && std::isfinite(cloud.intensity[i])) valid.push_back(cloud.intensity[i]);
  if (valid.empty()) return img;
  const auto k = static_cast<std::size_t>(config.white_quantile * static_cast<double>(valid.size() - 1));
  std::nth_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(k), valid.end());
  const float white = valid[k] > 0.0f ? valid[k] : 1.0f;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = cloud.Index(static_cast<std::uint32_t>(u), static_cast<std::uint32_t>(v));
      const float a = cloud.intensity[i];
      if (!cloud.IsValid(i) || !std::isfinite(a)) continue;
      img.gray.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(255.0f * std::max(0.0f, a) / white);
      img.mask.at<std::uint8_t>(v, u) = 255;
    }
  const int m = config.invalid_margin_px;
  if (m > 0) {
    cv::erode(img.mask, img.mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * m + 1, 2 * m + 1)),
              cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  return img;
}

cv::Ptr<cv::Feature2D> MakeDetector(const FeatureOdometryConfig& config) {
  const int n = static_cast<int>(config.max_features);
  switch (config.detector) {
    case FeatureDetector::kOrb:
      // A 176×144 ToF image: the default 31-pixel patch and border would leave little of it.
      return cv::ORB::create(n, 1.2f, 4, 15, 0, 2, cv::ORB::HARRIS_SCORE, 15, 10);
    case FeatureDetector::kAkaze:
      return cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, 1e-4f, 3, 4);
    case FeatureDetector::kSift:
      return cv::SIFT::create(n);
  }
  return cv::SIFT::create(n);
}

struct Described {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Described Describe(cv::Feature2D& detector, const AmplitudeImage& img, std::size_t max_features) {
  Described d;
  detector.detect(img.gray, d.keypoints, img.mask);
  cv::KeyPointsFilter::retainBest(d.keypoints, static_cast<int>(max_features));
  if (!d.keypoints.empty()) detector.compute(img.gray, d.keypoints, d.descriptors);
  return d;
}

}  // namespace

ImageMatches MatchAmplitudeImages(const PointCloud& source, const PointCloud& target,
                                  const FeatureOdometryConfig& config) {
  cv::setNumThreads(1);
  const cv::Ptr<cv::Feature2D> detector = MakeDetector(config);
  const Described s = Describe(*detector, ToImage(source, config), config.max_features);
  const Described t = Describe(*detector, ToImage(target, config), config.max_features);
  ImageMatches out;
  out.source_keypoints = s.keypoints.size();
  out.target_keypoints = t.keypoints.size();
  if (s.descriptors.rows < 1 || t.descriptors.rows < 2) return out;
  const int norm = config.detector == FeatureDetector::kSift ? cv::NORM_L2 : cv::NORM_HAMMING;
  cv::BFMatcher matcher(norm);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(s.descriptors, t.descriptors, knn, 2);
  for (const auto& m : knn) {
    if (m.size() < 2 || !(m[0].distance < static_cast<float>(config.ratio) * m[1].distance)) continue;
    const cv::Point2f& ps = s.keypoints[static_cast<std::size_t>(m[0].queryIdx)].pt;
    const cv::Point2f& pt = t.keypoints[static_cast<std::size_t>(m[0].trainIdx)].pt;
    out.matches.push_back({ps.x, ps.y, pt.x, pt.y});
  }
  return out;
}

}  // namespace facet::registration::detail
