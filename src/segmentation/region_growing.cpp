// Seed 000 algorithm 1: the outer loop (random seeds, keep regions of more than θ points) over
// the organized 8-neighbourhood or kd-tree neighbours.
#include "facet/segmentation/region_growing.hpp"

#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "detail/finalize.hpp"
#include "detail/local_offsets.hpp"
#include "detail/merge.hpp"
#include "detail/neighborhoods.hpp"
#include "detail/thin_strips.hpp"
#include "detail/region_grower.hpp"
#include "facet/search/kd_tree.hpp"
#include "facet/segmentation/cell_growing.hpp"
#include "detail/validate_options.hpp"

namespace facet {

namespace {
void RequirePositive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string(field) + " must be finite and > 0, got " + std::to_string(value));
}
}  // namespace

void Validate(const GrowThresholds& t) {
  RequirePositive(t.delta_m, "GrowThresholds.delta_m");
  RequirePositive(t.epsilon_m2, "GrowThresholds.epsilon_m2");
  RequirePositive(t.gamma_m, "GrowThresholds.gamma_m");
  if (t.theta < 2)
    throw std::invalid_argument("GrowThresholds.theta must be >= 2, got " + std::to_string(t.theta));
  RequirePositive(t.gamma_sigmas, "GrowThresholds.gamma_sigmas");
  RequirePositive(t.epsilon_sigmas, "GrowThresholds.epsilon_sigmas");
  if (!(t.refit_fraction >= 0.0) || !std::isfinite(t.refit_fraction))
    throw std::invalid_argument("GrowThresholds.refit_fraction must be finite and >= 0, got " +
                                std::to_string(t.refit_fraction));
  if (t.noise_aware) Validate(t.noise);
}

void Validate(const GrowConfig& config) {
  Validate(config.thresholds);
  detail::ValidateNeighborhoodOptions("GrowConfig", config.cell_size_px, config.max_neighbors);
  if (config.grow_cell_size_px == 1 || config.grow_cell_size_px > 16)
    throw std::invalid_argument("GrowConfig.grow_cell_size_px must be 0 or in 2..16, got " +
                                std::to_string(config.grow_cell_size_px));
  Validate(config.local_offsets);
}

namespace {

/// The outer loop: seeds in random order; grown regions of more than θ points are committed.
template <class ForEachNeighbor>
SegmentationResult GrowAll(const PointCloud& cloud, const GrowConfig& config,
                           std::vector<std::uint32_t>&& labels, ForEachNeighbor&& for_each_neighbor) {
  const detail::GrowRule rule = detail::GrowRule::From(config.thresholds, config.share_intersection_points,
                                                       detail::SensorOrigin(cloud));
  const detail::CellGrid cells(cloud, cloud.organized() ? config.cell_size_px : 0, rule);
  detail::RegionGrower grower(cloud.points, labels, rule, cells);
  std::vector<std::uint8_t> tried(cloud.size(), 0);  // seeds of dissolved regions are not retried
  std::vector<PlaneAccumulator> regions;
  std::vector<SharedPoint> shared;
  auto grow_from = [&](std::uint32_t seed) {
    if (labels[seed] != 0 || tried[seed]) return;
    const std::size_t size = grower.Grow(seed, for_each_neighbor);
    if (size > config.thresholds.theta && grower.moments().Fit().valid) {
      regions.push_back(grower.moments());
      const auto id = static_cast<std::uint32_t>(regions.size());
      for (std::uint32_t m : grower.members()) {
        if (labels[m] == 0)
          labels[m] = id;
        else
          shared.push_back({m, id});
      }
      grower.BlockCurrentCells();
    } else {
      for (std::uint32_t m : grower.members()) tried[m] = 1;
    }
  };
  // Flattest first, then every point in random order (seed 000: a random unassigned point).
  if (config.seed_order == SeedOrder::kFlattestFirst) {
    if (cells.enabled()) {
      for (std::uint32_t c : cells.FlatOrder()) grow_from(cells.FirstInlier(c));
    } else if (!cloud.organized()) {
      detail::ForEachFlattestFirst(
          cloud, for_each_neighbor, [&](std::uint32_t i) { return labels[i] == 0 && !tried[i]; }, grow_from,
          [&](std::uint32_t i) {
            detail::PrefetchLine(&labels[i]);
            detail::PrefetchLine(&tried[i]);
          });
    }
  }
  // The points still free after the flat seeds, in random order (one pass over the labels
  // first: most points are taken by then, and visiting them at random would only miss the cache).
  std::vector<std::uint32_t> free_points;
  for (std::uint32_t i = 0; i < labels.size(); ++i)
    if (labels[i] == 0 && !tried[i]) free_points.push_back(i);
  std::mt19937_64 rng(config.seed);
  detail::ForEachInRandomOrder(free_points.size(), rng, [&](std::uint32_t k) { grow_from(free_points[k]); });
  auto refine = [&] {
    if (config.merge_coplanar && !config.share_intersection_points)
      detail::MergeCoplanarRegions(cloud.points, labels, regions, rule, for_each_neighbor);
    if (config.refine_boundaries && !config.share_intersection_points)
      detail::RefineRegions(cloud, labels, regions, rule, for_each_neighbor);
  };
  refine();
  // Noise-aware, organized: parts of a region offset from its plane are grown again on their own.
  if (!config.share_intersection_points)
    detail::SplitLocalOffsets(
        cloud, labels, regions, rule, config.local_offsets, config.thresholds.theta,
        [&](const std::vector<detail::ReleasedPoint>& released) {
          for (const detail::ReleasedPoint& r : released) tried[r.index] = 0;
          for (const detail::ReleasedPoint& r : released) grow_from(r.index);
        },
        refine);
  return detail::Finalize(cloud, std::move(labels), regions, std::move(shared), config.thresholds.theta);
}

}  // namespace

SegmentationResult GrowRegionsOrganized(const PointCloud& cloud, const GrowConfig& config) {
  Validate(config);
  if (!cloud.organized()) return GrowRegionsUnorganized(cloud, config);
  if (config.grow_cells) {
    CellGrowWorkspace workspace;
    return GrowRegionsCells(cloud, config, workspace);
  }
  cloud.CheckConsistent();
  std::vector<std::uint32_t> labels;
  std::size_t valid = 0;
  if (auto status = detail::PrepareLabels(cloud, config.thresholds.theta, labels, valid))
    return detail::EmptyResult(cloud, *status);
  detail::ImageNeighbors neighbors{cloud.width, cloud.height};
  return GrowAll(cloud, config, std::move(labels), neighbors);
}

SegmentationResult GrowRegionsUnorganized(const PointCloud& cloud, const GrowConfig& config) {
  Validate(config);
  cloud.CheckConsistent();
  std::vector<std::uint32_t> labels;
  std::size_t valid = 0;
  if (auto status = detail::PrepareLabels(cloud, config.thresholds.theta, labels, valid))
    return detail::EmptyResult(cloud, *status);
  const std::size_t k = config.max_neighbors;
  const auto table = detail::NeighborTable(cloud, k, static_cast<float>(config.thresholds.delta_m));
  detail::TableNeighbors neighbors{&table, k};
  return GrowAll(cloud, config, std::move(labels), neighbors);
}

}  // namespace facet
