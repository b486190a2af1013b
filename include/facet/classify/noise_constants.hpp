#pragma once
/// \file Estimating the constants d1, d2 of eq. 18 from data with known normals (seed 002
/// §3.1.4), by least squares on the linear system of eq. 19 and by RANSAC.
///
/// Per point: r_i is the support (k from k0 to k_threshold) whose PCA normal is closest to the
/// known normal (no row when that is the largest support searched: a censored value, typical of
/// flat surfaces); ρ_i and κ_i are estimated at k0 as in SelectScales; σ_i from the noise model.
/// Eq. 19 row: [σ_i / (κ_i √(ε ρ_i)),  σ_i² / κ_i] · [d1 d2]ᵀ = r_i³. Fits are constrained to
/// d1, d2 >= 0 (both terms of eq. 18 are non-negative).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "facet/classify/scale_selection.hpp"

namespace facet::classify {

struct NoiseConstantsConfig {
  ScaleSelectionConfig selection;         ///< k0, epsilon, k_threshold, k_min, noise, assumed_range_m
  std::uint32_t ransac_iterations = 500;  ///< [-], >= 1
  double inlier_tolerance = 0.15;         ///< [-], > 0: |r_fit − r_i| <= tolerance · r_i is an inlier
  std::uint64_t seed = 1;                 ///< RANSAC sampling seed
};
/// Throws std::invalid_argument naming the field.
void Validate(const NoiseConstantsConfig& config);

struct NoiseConstants {
  double d1 = 0.0;
  double d2 = 0.0;
  std::size_t inliers = 0;  ///< rows within inlier_tolerance of the fit
  bool valid = false;       ///< false with fewer than 2 usable rows or a singular system
};

/// The eq. 19 system: rows a_i (2 columns) and targets r_i³.
struct NoiseConstantsSystem {
  std::vector<Eigen::Vector2d> rows;
  std::vector<double> radii;  ///< r_i [m] (targets are r_i³)
};

/// Builds the system from the points `queries` of `cloud`, whose `normals` are the known ones
/// (points with a NaN normal, a degenerate or a flat neighbourhood give no row).
NoiseConstantsSystem BuildNoiseConstantsSystem(const PointCloud& cloud, const std::vector<std::size_t>& queries,
                                               const NoiseConstantsConfig& config);

/// The same over up to `max_queries` points of `cloud` (evenly spaced in index order among the
/// valid points with a finite known normal; 0 = all). Throws
/// std::invalid_argument when the cloud has no normals.
NoiseConstantsSystem BuildNoiseConstantsSystem(const PointCloud& cloud, std::size_t max_queries,
                                               const NoiseConstantsConfig& config);

/// Appends `more`'s rows to `system` (several calibration clouds make one system).
void Append(NoiseConstantsSystem& system, const NoiseConstantsSystem& more);

/// True when the constants can be used in ScaleSelectionConfig (d1 > 0, d2 >= 0, finite).
bool Usable(const NoiseConstants& constants);

struct NoiseConstantsResult {
  NoiseConstants least_squares;  ///< pseudo-inverse solution over every row
  NoiseConstants ransac;         ///< best 2-row sample by inlier count, refitted on its inliers
};
NoiseConstantsResult FitNoiseConstants(const NoiseConstantsSystem& system,
                                       const NoiseConstantsConfig& config);

}  // namespace facet::classify
