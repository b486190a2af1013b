#include "feature_method.hpp"

#include <cmath>

#include "cli_common.hpp"

namespace facet::cli {

void AddFeatureOptions(CLI::App& sub, FeatureOptions& options) {
  const registration::FeatureOdometryConfig d;
  sub.add_option("--detector", options.detector,
                 "with --method features: orb, akaze or sift keypoints on the amplitude image (default " +
                     registration::ToString(d.detector) + "; ratio test " + Number(d.ratio) + ", RANSAC " +
                     std::to_string(d.ransac_iterations) + " iterations, " + Number(d.ransac_tolerance_m) +
                     " m tolerance)");
  sub.add_flag("--refine", options.refine, "with --method features: refine the feature pose by point-to-plane ICP on the depth");
}

registration::FeatureOdometryConfig FeatureConfigFrom(const std::string& command, const FeatureOptions& options,
                                                      const registration::IcpConfig& icp) {
  registration::FeatureOdometryConfig c;
  try {
    c.detector = registration::FeatureDetectorFromString(options.detector);
  } catch (const std::invalid_argument& e) {
    throw UsageError(command + ": --detector: " + e.what());
  }
  c.refine_icp = options.refine;
  c.icp = icp;
  return c;
}

nlohmann::json FeatureJson(const registration::FeatureResult& r) {
  const auto sigma = [&](int first) { return std::sqrt(std::max(0.0, r.covariance.block<3, 3>(first, first).trace())); };
  nlohmann::json j = {{"status", registration::ToString(r.status)},
                      {"reason", r.reason},
                      {"source_keypoints", r.source_keypoints},
                      {"target_keypoints", r.target_keypoints},
                      {"matches", r.matches},
                      {"matches_3d", r.matches_3d},
                      {"ransac_inliers", r.ransac_inliers},
                      {"inliers", r.inliers},
                      {"model", r.model == registration::RansacModel::kRigid ? "rigid" : "translation"},
                      {"rmse", r.rmse_m},
                      {"refined", r.refined},
                      {"sigma_translation_m", sigma(0)},
                      {"sigma_rotation_deg", sigma(3) * 180.0 / M_PI}};
  return j;
}

}  // namespace facet::cli
