#pragma once
/// \file Terrain classification of seed 002 §3.2: saliency features at a scale, one Gaussian
/// mixture per class, Bayes rule with class priors (eq. 22–23).
///
/// Five ways to pick the scale (ScaleMethod): the adaptive scale of eq. 18/20 with the features
/// of exactly that neighbourhood (§3.2.1); the adaptive scale rounded to the nearest of a set of
/// radii, each with its own classifier (§4.4: "trained at scales ranging from 0.1 cm to 2 m ...
/// rounding the given support region to the nearest subdivision"); one fixed radius (§4.4
/// baseline, 0.4 m); the naive multi-scale classifier of §4.5 (one classifier per radius; a
/// point takes the label of the most confident one); or (ours, not the paper's) the same
/// per-radius mixtures combined by naive Bayes: log P(C) + Σ_radius log p(f_radius | C), so that
/// every scale votes instead of the most confident one.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "facet/classify/features.hpp"
#include "facet/classify/gmm.hpp"
#include "facet/classify/grid_scales.hpp"
#include "facet/classify/scale_selection.hpp"

namespace facet::classify {

enum class ScaleMethod : std::uint8_t {
  kAdaptive = 0,
  kFixed = 1,
  kMultiScale = 2,
  kAdaptiveGrid = 3,
  kMultiJoint = 4,
};
std::string ToString(ScaleMethod m);
/// Parses "adaptive" / "fixed" / "multi" / "adaptive-grid" / "multi-joint"; throws
/// std::invalid_argument otherwise.
ScaleMethod ParseScaleMethod(const std::string& text);
/// True for the methods with one classifier per radius of multi_radii_m.
bool UsesRadii(ScaleMethod m);

/// Where the neighbourhoods' moments come from.
enum class NeighborhoodMode : std::uint8_t {
  kExact = 0,  ///< kNN / radius searches in the kd-tree (SelectScales, MultiRadiusScales)
  kGrid = 1,   ///< multi-resolution voxel-grid moments (GridSelectScales, GridMultiRadiusScales)
};
std::string ToString(NeighborhoodMode m);
/// Parses "exact" / "grid"; throws std::invalid_argument otherwise.
NeighborhoodMode ParseNeighborhoodMode(const std::string& text);

/// How features are computed; stored in the model so that apply computes them as train did.
struct FeatureSpec {
  ScaleMethod method = ScaleMethod::kAdaptive;
  ScaleSelectionConfig selection;  ///< kAdaptive
  FixedScaleConfig fixed;          ///< kFixed: fixed.radius_m; kMultiScale: k_min, max_neighbors
  /// [m] kMultiScale, kMultiJoint, kAdaptiveGrid (0.1–2 m)
  std::vector<double> multi_radii_m = {0.1, 0.2, 0.4, 0.8, 1.4, 2.0};
  FeatureNormalization normalization = FeatureNormalization::kSum;
  /// kExact by default: kGrid (fast) misses the fence target at density 1 (docs/classification.md)
  NeighborhoodMode neighborhoods = NeighborhoodMode::kExact;
  GridScaleConfig grid;  ///< kGrid
};
/// Throws std::invalid_argument naming the field.
void Validate(const FeatureSpec& spec);

/// Classifiers a model of this spec holds: one per radius (UsesRadii) or one.
std::size_t ClassifierCount(const FeatureSpec& spec);
/// The scale of every query under `spec`: one result per classifier, and for kAdaptiveGrid the
/// adaptive scale first (so ClassifierCount + 1 results).
/// kGrid ignores `tree`.
std::vector<ScaleSelectionResult> ComputeScales(const PointCloud& cloud, const search::KdTree& tree,
                                                const std::vector<std::size_t>& queries,
                                                const FeatureSpec& spec);
/// The same, building the kd-tree only for kExact.
std::vector<ScaleSelectionResult> ComputeScales(const PointCloud& cloud, const std::vector<std::size_t>& queries,
                                                const FeatureSpec& spec);

struct ClassModel {
  std::uint32_t class_id = 0;  ///< 1 vegetation, 2 surface, 3 linear
  double prior = 0.0;          ///< P(C_i) of eq. 23, in (0, 1]
  std::size_t samples = 0;     ///< training samples the mixture saw
  GaussianMixture mixture;     ///< over standardised features
};

/// The classifier of one scale: features are standardised ((f − mean) / scale) before the mixtures.
struct ScaleClassifier {
  double radius_m = 0.0;  ///< [m] the fixed radius; 0 for the adaptive scale
  Eigen::Vector3d feature_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d feature_scale = Eigen::Vector3d::Ones();  ///< > 0
  std::vector<ClassModel> classes;
};

struct ClassifierModel {
  FeatureSpec spec;
  std::vector<ScaleClassifier> scales;  ///< one (adaptive, fixed) or one per multi_radii_m
};

struct TrainConfig {
  FeatureSpec spec;
  EmConfig em;
  std::size_t max_queries_per_cloud = 5000;  ///< [points], >= 1: labelled points sampled per class and cloud
  std::size_t max_samples_per_class = 4000;  ///< [points], >= 1: EM samples per class
  bool uniform_priors = false;  ///< true: P(C_i) = 1/3; false: class frequencies of all labelled points
  std::uint64_t seed = 1;       ///< sampling seed
};
/// Throws std::invalid_argument naming the field.
void Validate(const TrainConfig& config);

/// A training cloud and its class per point (0 = not used).
struct LabelledCloud {
  const PointCloud* cloud = nullptr;
  std::vector<std::uint32_t> classes;
};

struct TrainResult {
  ClassifierModel model;
  std::size_t samples[4] = {0, 0, 0, 0};       ///< labelled points used per class id (index 0 unused)
  std::size_t degenerate = 0;                  ///< sampled points without features (skipped)
  std::vector<std::uint32_t> missing_classes;  ///< classes without enough samples (not in the model)
};

/// Trains one mixture per class. Throws std::invalid_argument when no class has enough samples
/// or a `classes` vector does not match its cloud.
TrainResult TrainClassifier(const std::vector<LabelledCloud>& clouds, const TrainConfig& config);

struct PointClass {
  std::uint32_t class_id = 0;  ///< 0 when the point has no features
  float confidence = 0.0f;     ///< posterior P(C | f) of the chosen class, in [0, 1]
};
/// Bayes rule (eq. 23) on one feature vector (not standardised).
PointClass ClassifyFeature(const ScaleClassifier& classifier, const Eigen::Vector3d& feature);
/// kMultiJoint: naive Bayes over scales, argmax_C log P(C) + Σ_s log p(f_s | C), over the scales s
/// with a feature (`features[s]` empty: no neighbourhood there; features not standardised). A class
/// without a mixture at one of those scales is left out; P(C) is taken from the last of them.
/// Unclassified when no scale has a feature. `features` has one entry per classifier.
PointClass ClassifyFeaturesJointly(const std::vector<ScaleClassifier>& classifiers,
                                   const std::vector<std::optional<Eigen::Vector3d>>& features);

struct ClassificationResult {
  std::vector<std::uint32_t> classes;    ///< per query: class id, 0 = unclassified (degenerate)
  std::vector<float> confidence;         ///< per query
  std::vector<PointScale> scales;        ///< per query: the (first) scale with status and normal
  std::size_t counts[4] = {0, 0, 0, 0};  ///< queries per class id (index 0 = unclassified)
};

/// Classifies `queries` of `cloud` (every point when empty). Throws std::invalid_argument for a
/// model without a classifier.
ClassificationResult ClassifyCloud(const PointCloud& cloud, const ClassifierModel& model,
                                   const std::vector<std::size_t>& queries = {});

}  // namespace facet::classify
