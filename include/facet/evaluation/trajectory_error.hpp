#pragma once
/// \file Trajectory errors against a reference: the absolute trajectory error (ATE, positions and
/// orientations) after an optional rigid alignment (Umeyama, no scale) of the positions, and
/// relative errors over pose pairs a fixed travelled distance apart along the reference
/// (Kümmerle et al. 2009 style): for each pose i the first j whose reference path length from i
/// reaches L, error E = (ref_i⁻¹ ref_j)⁻¹ (est_i⁻¹ est_j). One computation for `facet eval
/// trajectory`, `facet odometry` and the run's sequence stage.
#include <cstddef>
#include <vector>

#include "facet/io/trajectory.hpp"

namespace facet::evaluation {

/// How the estimate is brought into the reference's frame before the absolute errors.
enum class TrajectoryAlignment {
  kRigid,  ///< the rotation and translation (no scale) that fit the estimated positions best (Umeyama)
  kNone,   ///< none: the estimate is already in the reference's frame (e.g. started at its first pose)
};

/// How estimated poses are paired with reference poses.
enum class TrajectoryAssociation {
  kAuto,   ///< by index when both have the same length and stamps, else by nearest time stamp
  kIndex,  ///< by index; both must have the same length (one pose per frame, whatever the stamps)
};

struct TrajectoryErrorConfig {
  std::vector<double> segment_lengths_m = {1.0, 10.0};  ///< [m], each > 0
  double max_time_difference_s = 0.01;  ///< [s], >= 0, association by time stamp
  TrajectoryAlignment alignment = TrajectoryAlignment::kRigid;
  TrajectoryAssociation association = TrajectoryAssociation::kAuto;
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const TrajectoryErrorConfig& config);

/// For a chain of frame poses that starts at the reference's first pose (odometry over a folder
/// of frames with its poses.txt): one pose per frame, paired by index, no alignment.
inline TrajectoryErrorConfig FramewiseErrorConfig() {
  TrajectoryErrorConfig c;
  c.alignment = TrajectoryAlignment::kNone;
  c.association = TrajectoryAssociation::kIndex;
  return c;
}

struct SegmentError {
  double length_m = 0.0;
  std::size_t pairs = 0;
  double translation_mean_m = 0.0, translation_rmse_m = 0.0;
  double rotation_mean_deg = 0.0, rotation_rmse_deg = 0.0;
};

enum class TrajectoryErrorStatus {
  kOk,
  kTooFewMatches,   ///< fewer than 2 associated pose pairs
  kLengthMismatch,  ///< association by index with trajectories of different lengths
};

struct TrajectoryError {
  TrajectoryErrorStatus status = TrajectoryErrorStatus::kTooFewMatches;
  std::size_t matched = 0;       ///< associated pose pairs
  bool by_index = false;         ///< associated by position in the files
  double ate_rmse_m = 0.0, ate_mean_m = 0.0, ate_max_m = 0.0;
  double rotation_rmse_deg = 0.0, rotation_max_deg = 0.0;  ///< orientation error after the alignment
  double reference_length_m = 0.0;
  std::vector<SegmentError> segments;
};

/// Pairs est with ref as config.association says (kAuto: by index when they have the same length
/// and time stamps within max_time_difference_s, repeated or zero stamps included, else each
/// estimate with the reference pose nearest in time within max_time_difference_s), then the
/// errors. Fewer than 2 matches or, by index, different lengths: a status, no errors.
TrajectoryError EvaluateTrajectory(const std::vector<io::StampedPose>& est, const std::vector<io::StampedPose>& ref,
                                   const TrajectoryErrorConfig& config = {});

}  // namespace facet::evaluation
