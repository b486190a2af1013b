#pragma once
/// \file Seed 003 §3: the relations between extracted planes that the `labeling(P0, …)` clause
/// lists, computed with the tolerances of RelationConfig.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "facet/core/plane.hpp"
#include "facet/semantic/relations_vocabulary.hpp"

namespace facet::semantic {

/// In-plane extent of a plane's points [m], robust to stray points (RelationConfig::extent_trim).
struct PlaneExtent {
  double up_m = 0.0;    ///< along the in-plane direction closest to up (0 for a horizontal plane)
  double side_m = 0.0;  ///< along the in-plane horizontal direction; horizontal planes: the larger extent
};

/// One extracted plane as the labelling sees it.
struct PlaneObservation {
  Plane plane;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< [m]
  std::size_t points = 0;
  std::optional<PlaneExtent> extent;  ///< unknown (e.g. planes JSON without points): no size relation
};

struct RelationConfig {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< unit up axis of the scene
  double angle_tol_deg = 10.0;        ///< parallel: angle ≤ tol; orthogonal: |90° − angle| ≤ tol; else oblique
  double orientation_tol_deg = 10.0;  ///< horizontal: normal within tol of up; vertical: within tol of 90°
  double height_tol_m = 0.15;         ///< equalheight: centroid heights within tol; else above / under
  double small_up_m = 1.2;            ///< vertical planes lower than this are small (clutter)
  double small_side_m = 1.0;          ///< non-vertical planes with both extents below this are small
  double door_min_up_m = 1.6;         ///< doorsize: vertical plane with up extent in [min, max]
  double door_max_up_m = 2.4;
  double door_min_side_m = 0.5;       ///< ... and side extent in [min, max]
  double door_max_side_m = 1.4;
  double extent_trim = 0.01;          ///< fraction of points ignored at each end of an extent
};

/// Throws std::invalid_argument naming the field.
void Validate(const RelationConfig& config);

/// Every relation observed between the planes: unary[i][g] and binary[i·n + j][g] for the four
/// groups (binary only for the two binary groups; nullopt where unknown, i.e. size without extent).
struct CompiledRelations {
  std::size_t plane_count = 0;
  std::vector<std::array<std::optional<Relation>, 2>> unary;   ///< [i] orientation, size
  std::vector<std::array<Relation, 2>> binary;                 ///< [i·n + j] angle, height (i ≠ j)
  const std::array<Relation, 2>& Between(std::size_t i, std::size_t j) const { return binary[i * plane_count + j]; }
};

CompiledRelations CompileRelations(const std::vector<PlaneObservation>& planes, const RelationConfig& config);

/// Extent of `points` on `plane` (see PlaneExtent), nullopt for fewer than 3 points.
std::optional<PlaneExtent> MeasureExtent(const Plane& plane, const std::vector<Eigen::Vector3d>& points,
                                         const RelationConfig& config);

/// The relations of one plane / one ordered pair (exposed for tests and the refinement).
Relation Orientation(const Plane& p, const RelationConfig& config);
std::optional<Relation> Size(const PlaneObservation& p, const RelationConfig& config);
Relation Angle(const Plane& a, const Plane& b, const RelationConfig& config);
Relation Height(const PlaneObservation& a, const PlaneObservation& b, const RelationConfig& config);

}  // namespace facet::semantic
