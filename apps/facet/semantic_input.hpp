#pragma once
// Shared by `facet label` and `facet refine`: knowledge, up axis and the planes of the input.
#include <optional>
#include <string>

#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/segmentation_result.hpp"
#include "facet/semantic/knowledge.hpp"
#include "facet/semantic/scene.hpp"

namespace facet::cli {

/// The --knowledge file, or the compiled-in default (config/knowledge/indoor.pl) when empty.
semantic::Knowledge KnowledgeOption(const std::string& path);
/// "X,Y,Z" → unit vector; throws UsageError naming --up.
Eigen::Vector3d UpOption(const std::string& text);

/// The planes of IN: a planes JSON (facet planes -o; needs centroid, optional extent [up, side])
/// or a point file segmented by region growing (then cloud and segmentation are set).
struct SemanticInput {
  semantic::ObservedScene scene;
  std::optional<PointCloud> cloud;
  std::optional<SegmentationResult> segmentation;
};
/// `level`: relations.up becomes semantic::LevelledUp of the planes (extents measured again).
SemanticInput ReadSemanticInput(const std::string& path, semantic::RelationConfig& relations, bool level);

}  // namespace facet::cli
