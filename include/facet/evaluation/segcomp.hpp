#pragma once
/// \file Segmentation comparison metrics of Hoover et al. 1996 ("An experimental comparison of
/// range image segmentation algorithms", PAMI 18(7)), as their SegComp compare tool defines them.
///
/// Regions are the sets of points sharing a non-zero label. Points whose ground-truth label is 0
/// (unlabelled, shadow, invalid) take part in nothing: they count neither towards a machine
/// region's size nor towards any overlap. Machine label 0 is "unexplained" and forms no region.
/// With M_m = size of machine region m, N_n = size of ground-truth region n, O_mn = their overlap
/// and a tolerance 0.5 < T ≤ 1:
/// - correct detection of (m, n): O_mn ≥ T·M_m and O_mn ≥ T·N_n;
/// - over-segmentation of n into m_1..m_x (x ≥ 2): O_{m_i n} ≥ T·M_{m_i} ∀i and Σ_i O_{m_i n} ≥ T·N_n;
/// - under-segmentation of n_1..n_x (x ≥ 2) into m: O_{m n_i} ≥ T·N_{n_i} ∀i and Σ_i O_{m n_i} ≥ T·M_m;
/// - missed: a ground-truth region in none of the above; noise: a machine region in none.
/// Classification proceeds in that order and a region takes part in at most one instance, as in the
/// compare tool. Counts are of instances (an over-segmentation is one instance).
#include <cstdint>
#include <optional>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::evaluation {

struct SegCompConfig {
  double tolerance = 0.8;           ///< T [-], in (0.5, 1]
  bool compute_angles = true;       ///< fit planes to correct detections and compare adjacent pairs
  std::uint32_t min_adjacent_pixels = 1;  ///< 4-connected boundary pixels for two regions to be adjacent, ≥ 1
};
void Validate(const SegCompConfig& config);

/// One correct detection.
struct CorrectDetection {
  std::uint32_t machine_label = 0;
  std::uint32_t truth_label = 0;
  std::uint64_t overlap = 0;
};

struct SegCompResult {
  double tolerance = 0.0;
  std::size_t truth_regions = 0;    ///< ground-truth regions considered
  std::size_t machine_regions = 0;  ///< machine regions considered
  std::size_t correct = 0;
  std::size_t over_segmented = 0;   ///< instances (ground-truth regions split)
  std::size_t under_segmented = 0;  ///< instances (machine regions merging several)
  std::size_t missed = 0;           ///< ground-truth regions
  std::size_t noise = 0;            ///< machine regions
  std::vector<CorrectDetection> correct_detections;
  std::vector<std::uint32_t> missed_labels;   ///< ground-truth labels that were missed
  std::vector<std::uint32_t> noise_labels;    ///< machine labels counted as noise
  /// Angle error between adjacent correctly detected pairs [deg]: |angle(gt_i, gt_j) −
  /// angle(ms_i, ms_j)|; mean and standard deviation; nullopt when no adjacent pair exists or the
  /// cloud is not organized.
  std::optional<double> angle_error_mean_deg;
  std::optional<double> angle_error_std_deg;
  std::size_t angle_pairs = 0;
};

/// Compares per-point machine labels with ground-truth labels of the same points. `points` (may be
/// nullptr) gives the geometry for the angle metric; it must be organized for adjacency. Throws
/// std::invalid_argument when the sizes differ.
SegCompResult CompareSegmentations(const std::vector<std::uint32_t>& machine,
                                   const std::vector<std::uint32_t>& truth, const PointCloud* points,
                                   const SegCompConfig& config = {});

/// The performance curves: one result per tolerance (angle metric off).
std::vector<SegCompResult> SweepTolerance(const std::vector<std::uint32_t>& machine,
                                          const std::vector<std::uint32_t>& truth,
                                          const std::vector<double>& tolerances);

}  // namespace facet::evaluation
