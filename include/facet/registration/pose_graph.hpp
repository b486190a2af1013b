#pragma once
/// \file Multi-scan global consistency (seed 003 §1.4, "simultaneous matching"): poses of a
/// sequence of scans refined together from pairwise constraints (consecutive ICP results and loop
/// closures), by non-linear least squares (Ceres) on SE(3). The first pose is held fixed.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/pose.hpp"

namespace facet::registration {

/// One pairwise constraint: the measured T_from_to (e.g. ICP's T_target_source with target =
/// `from`, source = `to`).
struct PoseGraphEdge {
  std::size_t from = 0, to = 0;
  Pose3 T_from_to;
  double weight = 1.0;  ///< [-], > 0: scales both sigmas by 1/sqrt(weight)
};

struct PoseGraphConfig {
  double translation_sigma_m = 0.01;   ///< [m], > 0: standard deviation of an edge's translation
  double rotation_sigma_rad = 0.005;   ///< [rad], > 0: ... and of its rotation (small-angle vector)
  /// [-], >= 0: Huber loss scale on each edge's whitened residual norm (0: plain least squares);
  /// a wrong loop closure then pulls linearly, not quadratically.
  double huber_scale = 3.0;
  std::size_t max_iterations = 100;  ///< [-], 1..10000
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const PoseGraphConfig& config);

enum class PoseGraphStatus : std::uint8_t {
  kConverged,      ///< the solver reported convergence
  kNotConverged,   ///< iteration limit or solver failure (poses are the last iterate)
  kInvalidInput,   ///< an edge names a missing pose, joins a pose to itself, or is not finite
};
std::string ToString(PoseGraphStatus status);

struct PoseGraphResult {
  std::vector<Pose3> poses;  ///< T_world_i, pose 0 as given
  PoseGraphStatus status = PoseGraphStatus::kInvalidInput;
  std::string reason;
  double initial_cost = 0.0, final_cost = 0.0;  ///< ½ Σ whitened squared residuals (after the loss)
  std::size_t iterations = 0;
};

/// Refines `initial` (T_world_i) so that the edges hold as well as possible.
PoseGraphResult OptimizePoseGraph(const std::vector<Pose3>& initial, const std::vector<PoseGraphEdge>& edges,
                                  const PoseGraphConfig& config = {});

}  // namespace facet::registration
