#pragma once
/// \file Obstacle recognition of seed 004 §3.5: the close-range points (after the background
/// gate) are split by k-means into two clusters (plants left and right), each cluster's bounding
/// box gives height and width, and a box that cuts a rectangle in front of the robot makes the
/// robot steer away from it.
///
/// k-means always returns two clusters (§4.1, §5), so the split is checked before it is
/// trusted: both clusters need min_cluster_points, the mean silhouette (Rousseeuw 1987, on an
/// evenly strided subsample) must reach min_silhouette and the gap between the clusters along the
/// line through their centroids (5 % / 95 % quantiles) must reach min_separation_m. A box cuts
/// the rectangle only with min_points_inside of its points in it (a lone noise point does not
/// steer the robot; the paper uses the box alone).
///
/// A split that fails the checks, or whose clusters are not on opposite sides of the robot (one
/// row cut in two), is not plants left and right: when one_side_fraction of the close points lie
/// on one side they are one obstacle there (kOneSided: steer away if it reaches into the
/// rectangle); otherwise the decision is kUntrusted, and an untrusted decision never says
/// straight while points lie inside the rectangle: it says stop.
///
/// Points are in the robot's level frame: x forward, y left, z up, origin at the sensor.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace facet::voxel {

struct ObstacleConfig {
  double ahead_min_m = 0.0;              ///< [m]: the rectangle spans x in [ahead_min_m, ahead_max_m]
  double ahead_max_m = 1.0;              ///< [m], > ahead_min_m
  double half_width_m = 0.25;            ///< [m], > 0: and |y| <= half_width_m
  std::size_t min_points = 30;           ///< [-], >= 2: fewer close points are not clustered
  std::size_t min_points_inside = 1;     ///< [-], >= 1: fewer points inside the rectangle are noise
  std::size_t min_cluster_points = 10;   ///< [-], >= 1
  double min_silhouette = 0.5;           ///< [-], [-1, 1]
  double min_separation_m = 0.05;        ///< [m]: gap between the clusters (negative: overlap allowed)
  double one_side_fraction = 0.95;       ///< [-], (0.5, 1]: share of points on one side for kOneSided
  std::uint32_t max_iterations = 50;     ///< [-], >= 1
  std::size_t silhouette_samples = 256;  ///< [-], >= 2: points used for the silhouette
};
void Validate(const ObstacleConfig& config);

enum class Steering : std::uint8_t { kStraight, kLeft, kRight, kStop };
const char* ToString(Steering steering);

enum class ObstacleStatus : std::uint8_t {
  kOk,         ///< two trusted clusters
  kNoPoints,   ///< nothing close: straight
  kFewPoints,  ///< too few close points to cluster; decided from the rectangle alone
  kUntrusted,  ///< the clustering failed its checks and the points are on both sides: stop if blocked
  kOneSided,   ///< no left/right split, but the close points lie on one side: one obstacle there
};
const char* ToString(ObstacleStatus status);

struct ObstacleCluster {
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();  ///< [m] box
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();                            ///< [m]
  std::size_t points = 0;
  std::size_t points_inside = 0;  ///< of them inside the rectangle
  bool cuts_rectangle = false;    ///< the box overlaps the rectangle with >= min_points_inside points in it
  double height_m() const { return max.z() - min.z(); }
  double width_m() const { return max.y() - min.y(); }
};

struct ObstacleDecision {
  ObstacleStatus status = ObstacleStatus::kNoPoints;
  Steering steering = Steering::kStraight;
  std::array<ObstacleCluster, 2> clusters;  ///< [0] left (larger centroid y), [1] right
  double silhouette = 0.0;
  double separation_m = 0.0;
  std::size_t points_in_rectangle = 0;
  std::uint32_t iterations = 0;
  bool trusted() const { return status == ObstacleStatus::kOk || status == ObstacleStatus::kNoPoints; }
};

/// Non-finite points are ignored. Deterministic: k-means starts from the leftmost and the
/// rightmost point.
ObstacleDecision DecideSteering(const std::vector<Eigen::Vector3f>& points_robot,
                                const ObstacleConfig& config = {});

/// True when the x–y box [min, max] overlaps the rectangle of `config`.
bool BoxCutsRectangle(const Eigen::Vector3d& min, const Eigen::Vector3d& max, const ObstacleConfig& config);

/// The steering rule for the two sides: both cut → stop, left cuts → right, right cuts → left.
Steering SteerAway(bool left_cuts, bool right_cuts);

}  // namespace facet::voxel
