#pragma once
/// \file From a segmented cloud to what the labelling and the refinement need: per plane its
/// observation (plane, centroid, points, extent) and its points.
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/segmentation_result.hpp"
#include "facet/semantic/labelling.hpp"
#include "facet/semantic/refine.hpp"

namespace facet::semantic {

struct ObservedScene {
  std::vector<PlaneObservation> planes;                ///< planes[k] for segmentation label k + 1
  std::vector<std::vector<Eigen::Vector3d>> points;    ///< the valid points of each plane [m]
};

/// Throws std::invalid_argument when labels and cloud differ in size.
ObservedScene ObserveScene(const PointCloud& cloud, const SegmentationResult& segmentation,
                           const RelationConfig& config);

/// The up axis levelled on the data (a scanner standing a few degrees off gravity tilts every
/// height comparison, e.g. the 3DTK Kurt3D scans by about 4°): the normal of the plane with the
/// most points among those within config.orientation_tol_deg of config.up, turned to config.up's
/// side; config.up when no plane is that close to horizontal.
Eigen::Vector3d LevelledUp(const std::vector<PlaneObservation>& planes, const RelationConfig& config);
/// The extents measured again with config.up (after levelling), for the planes with points.
void RemeasureExtents(ObservedScene& scene, const RelationConfig& config);

/// Model planes with the labels of `labelling` (one label id per plane of `scene`).
std::vector<ModelPlane> ModelPlanes(const ObservedScene& scene, const std::vector<std::size_t>& labels);

}  // namespace facet::semantic
