#pragma once
// --method features of `facet register` and `facet odometry`: the shared options (--detector,
// --refine) and the JSON fields of one feature alignment.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "facet/registration/features.hpp"

namespace facet::cli {

struct FeatureOptions {
  std::string detector = registration::ToString(registration::FeatureOdometryConfig{}.detector);
  bool refine = false;
};

/// Adds --detector and --refine to `sub` (help texts read the defaults from the Config).
void AddFeatureOptions(CLI::App& sub, FeatureOptions& options);
/// The config those options name, ICP refinement with `icp`; UsageError for an unknown detector.
registration::FeatureOdometryConfig FeatureConfigFrom(const std::string& command, const FeatureOptions& options,
                                                      const registration::IcpConfig& icp);
/// status, reason, keypoints, matches, inliers, model, rmse, refined, sigma_translation_m, sigma_rotation_deg.
nlohmann::json FeatureJson(const registration::FeatureResult& r);

}  // namespace facet::cli
