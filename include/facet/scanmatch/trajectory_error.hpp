#pragma once
/// \file Trajectory errors against a reference: the absolute trajectory error after a rigid
/// alignment (Umeyama, no scale) of the positions, and relative errors over pose pairs a fixed
/// travelled distance apart along the reference (Kümmerle et al. 2009 style): for each pose i
/// the first j whose reference path length from i reaches L, error E = (ref_i⁻¹ ref_j)⁻¹ (est_i⁻¹ est_j).
#include <cstddef>
#include <vector>

#include "facet/io/carmen.hpp"
#include "facet/io/trajectory.hpp"

namespace facet::scanmatch {

struct TrajectoryErrorConfig {
  std::vector<double> segment_lengths_m = {1.0, 10.0};  ///< [m], each > 0
  double max_time_difference_s = 0.01;  ///< [s], >= 0, association by time stamp
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const TrajectoryErrorConfig& config);

struct SegmentError {
  double length_m = 0.0;
  std::size_t pairs = 0;
  double translation_mean_m = 0.0, translation_rmse_m = 0.0;
  double rotation_mean_deg = 0.0, rotation_rmse_deg = 0.0;
};

enum class TrajectoryErrorStatus { kOk, kTooFewMatches };

struct TrajectoryError {
  TrajectoryErrorStatus status = TrajectoryErrorStatus::kTooFewMatches;
  std::size_t matched = 0;       ///< associated pose pairs
  bool by_index = false;         ///< associated by position in the files (same length, same stamps)
  double ate_rmse_m = 0.0, ate_mean_m = 0.0, ate_max_m = 0.0;
  double reference_length_m = 0.0;
  std::vector<SegmentError> segments;
};

/// Associates est and ref by index when they have the same length and time stamps within
/// max_time_difference_s (repeated or zero stamps included), else each estimate with the
/// reference pose nearest in time within max_time_difference_s. Fewer than 2 matches: status.
TrajectoryError EvaluateTrajectory(const std::vector<io::StampedPose>& est, const std::vector<io::StampedPose>& ref,
                                   const TrajectoryErrorConfig& config = {});

/// The reference trajectory of a (corrected) CARMEN log: each laser scan's robot pose at its
/// ipc time stamp.
std::vector<io::StampedPose> ReferenceFromCarmen(const io::CarmenLog& log);

}  // namespace facet::scanmatch
