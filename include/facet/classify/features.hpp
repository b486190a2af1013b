#pragma once
/// \file Saliency features (seed 002 eq. 21) at the scale chosen per point, and the fixed-radius
/// neighbourhoods of the baselines (§4.4: one 0.4 m radius; §4.5: one classifier per radius).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "facet/classify/scale_selection.hpp"
#include "facet/search/kd_tree.hpp"

namespace facet::classify {

/// How the eigenvalues become features.
enum class FeatureNormalization : std::uint8_t {
  kRaw = 0,  ///< eq. 21 as written: (λ1, λ2 − λ1, λ3 − λ2) [m²]; depends on the scale
  kSum = 1,  ///< the same divided by λ1 + λ2 + λ3 [-]: shape only, comparable across scales
};
std::string ToString(FeatureNormalization n);
/// Parses "raw" / "sum"; throws std::invalid_argument otherwise.
FeatureNormalization ParseFeatureNormalization(const std::string& text);

/// (point-ness, surface-ness, curve-ness) of eq. 21 from ascending eigenvalues. A zero total gives
/// zeros under kSum.
Eigen::Vector3d SaliencyFeatures(const Eigen::Vector3d& eigenvalues, FeatureNormalization normalization);

struct FixedScaleConfig {
  double radius_m = 0.4;               ///< [m], > 0: support radius (seed 002 §4.4: 40 cm)
  std::uint32_t max_neighbors = 3000;  ///< [points], >= k_min: the nearest this many within the radius
  std::uint32_t k_min = 6;             ///< [points], >= 3: fewer valid points is kTooFewNeighbors
};
/// Throws std::invalid_argument naming the field.
void Validate(const FixedScaleConfig& config);

/// The neighbourhood of radius_m at every query; same statuses as SelectScales (kConverged for a
/// usable neighbourhood), normals towards the sensor origin.
ScaleSelectionResult FixedRadiusScales(const PointCloud& cloud, const search::KdTree& tree,
                                       const std::vector<std::size_t>& queries,
                                       const FixedScaleConfig& config);
/// The same at several radii (config.radius_m is ignored), one result per radius: one radius
/// search per query at the largest radius, the smaller neighbourhoods are prefixes of its sorted
/// result. Throws std::invalid_argument for an empty list or a radius that is not > 0.
std::vector<ScaleSelectionResult> MultiRadiusScales(const PointCloud& cloud, const search::KdTree& tree,
                                                    const std::vector<std::size_t>& queries,
                                                    const std::vector<double>& radii_m,
                                                    const FixedScaleConfig& config);

}  // namespace facet::classify
