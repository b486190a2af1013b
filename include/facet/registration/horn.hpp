#pragma once
/// \file Horn's closed-form absolute orientation with unit quaternions (seed 003 eq. 1; Horn 1987):
/// the rigid transform T minimising Σ w_i ‖T·p_i − q_i‖² over matched point pairs.
#include <Eigen/Core>
#include <vector>

#include "facet/core/pose.hpp"

namespace facet::registration {

struct HornResult {
  bool valid = false;     ///< false: fewer than 3 pairs of positive weight, or non-finite input
  Pose3 T_target_source;  ///< maps source points onto target points
  /// Gap between the two largest eigenvalues of Horn's 4×4 matrix over the largest [-]: near 0 the
  /// rotation is not determined (all source points on one line, or a single point).
  double eigen_gap = 0.0;
  double rmse_m = 0.0;    ///< weighted RMS of ‖T·p − q‖ after the fit [m]
};

/// `weights` may be empty (all 1); otherwise one per pair, >= 0.
HornResult HornAlign(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                     const std::vector<double>& weights = {});

}  // namespace facet::registration
