#pragma once
/// \file The cycle test of the ICP iterations (icp.cpp's voxel planes, gicp.cpp), private to the
/// module: where the partner assignment is discontinuous the pose can cycle between a few poses
/// near the solution; a pose back within the tolerances of one of the last few is such a cycle
/// (no assignment moves it on, so the phase has settled).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "facet/core/pose.hpp"
#include "facet/registration/icp.hpp"

namespace facet::registration::detail {

class PoseCycle {
 public:
  explicit PoseCycle(std::size_t capacity) : capacity_(capacity) { recent_.reserve(capacity); }
  /// `next` lies within the translation and rotation tolerances of a remembered pose.
  bool Returns(const Pose3& next, const IcpConfig& config) const {
    for (const Pose3& before : recent_)
      if ((next.translation - before.translation).norm() < config.translation_tolerance_m &&
          RotationAngleBetween(next, before) < config.rotation_tolerance_rad)
        return true;
    return false;
  }
  /// `next` lies within one standard deviation of a remembered pose: the squared Mahalanobis length
  /// xᵀ·information·x of the left perturbation x = (rotation vector, translation) taking that pose
  /// to `next` is below `max_sq_sigmas`. `information` is the pose's inverse covariance (H / σ² of
  /// a Gauss–Newton step over the same left perturbation).
  bool ReturnsWithin(const Pose3& next, const Eigen::Matrix<double, 6, 6>& information, double max_sq_sigmas) const {
    for (const Pose3& before : recent_) {
      const Pose3 d = next * before.Inverse();
      const Eigen::AngleAxisd aa(d.rotation);
      Eigen::Matrix<double, 6, 1> x;
      x << aa.angle() * aa.axis(), d.translation;
      if (x.dot(information * x) < max_sq_sigmas) return true;
    }
    return false;
  }
  /// Remembers `pose`, forgetting the oldest beyond the capacity.
  void Push(const Pose3& pose) {
    if (recent_.size() == capacity_) recent_.erase(recent_.begin());
    recent_.push_back(pose);
  }
  void Clear() { recent_.clear(); }

 private:
  std::size_t capacity_;
  std::vector<Pose3> recent_;
};

}  // namespace facet::registration::detail
