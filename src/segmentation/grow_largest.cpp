// Seed 001 §3.1: several random seeds per round, keep the largest region, repeat.
#include "facet/segmentation/grow_largest.hpp"

#include <random>
#include <stdexcept>
#include <string>

#include "detail/finalize.hpp"
#include "detail/merge.hpp"
#include "detail/neighborhoods.hpp"
#include "detail/thin_strips.hpp"
#include "detail/region_grower.hpp"
#include "detail/validate_options.hpp"

namespace facet {

void Validate(const GrowLargestConfig& config) {
  Validate(config.thresholds);
  if (config.seeds_per_round < 1)
    throw std::invalid_argument("GrowLargestConfig.seeds_per_round must be >= 1, got 0");
  if (config.max_failed_rounds < 1)
    throw std::invalid_argument("GrowLargestConfig.max_failed_rounds must be >= 1, got 0");
  detail::ValidateNeighborhoodOptions("GrowLargestConfig", config.cell_size_px, config.max_neighbors);
}

namespace {

template <class ForEachNeighbor>
SegmentationResult Rounds(const PointCloud& cloud, const GrowLargestConfig& config,
                          std::vector<std::uint32_t>&& labels, ForEachNeighbor&& neighbors) {
  const detail::GrowRule rule = detail::GrowRule::From(config.thresholds, false, detail::SensorOrigin(cloud));
  const detail::CellGrid cells(cloud, cloud.organized() ? config.cell_size_px : 0, rule);
  detail::RegionGrower grower(cloud.points, labels, rule, cells);
  std::mt19937_64 rng(config.seed);
  std::vector<std::uint32_t> free_points;
  std::vector<std::uint32_t> best_members;
  std::vector<PlaneAccumulator> regions;
  std::size_t failed_rounds = 0;
  bool refresh = true;
  while (failed_rounds < config.max_failed_rounds) {
    if (refresh) {  // the unassigned points, rebuilt after each kept plane
      free_points.clear();
      for (std::uint32_t i = 0; i < labels.size(); ++i)
        if (labels[i] == 0) free_points.push_back(i);
      refresh = false;
    }
    if (free_points.size() <= config.thresholds.theta) break;
    std::uniform_int_distribution<std::size_t> pick(0, free_points.size() - 1);
    PlaneAccumulator best_moments;
    best_members.clear();
    for (std::size_t t = 0; t < config.seeds_per_round; ++t) {
      const std::size_t size = grower.Grow(free_points[pick(rng)], neighbors);
      if (size > best_members.size() && grower.moments().Fit().valid) {
        best_members = grower.members();
        best_moments = grower.moments();
      }
    }
    if (best_members.size() <= config.thresholds.theta) {
      ++failed_rounds;
      continue;
    }
    failed_rounds = 0;
    regions.push_back(best_moments);
    const auto id = static_cast<std::uint32_t>(regions.size());
    for (std::uint32_t m : best_members) labels[m] = id;
    grower.BlockCellsOf(best_members);
    refresh = true;
  }
  if (config.merge_coplanar) detail::MergeCoplanarRegions(cloud.points, labels, regions, rule, neighbors);
  if (config.refine_boundaries) detail::RefineRegions(cloud, labels, regions, rule, neighbors);
  return detail::Finalize(cloud, std::move(labels), regions, {}, config.thresholds.theta);
}

}  // namespace

SegmentationResult GrowLargestPlanes(const PointCloud& cloud, const GrowLargestConfig& config) {
  Validate(config);
  cloud.CheckConsistent();
  std::vector<std::uint32_t> labels;
  std::size_t valid = 0;
  if (auto status = detail::PrepareLabels(cloud, config.thresholds.theta, labels, valid))
    return detail::EmptyResult(cloud, *status);
  if (cloud.organized())
    return Rounds(cloud, config, std::move(labels), detail::ImageNeighbors{cloud.width, cloud.height});
  const auto table =
      detail::NeighborTable(cloud, config.max_neighbors, static_cast<float>(config.thresholds.delta_m));
  return Rounds(cloud, config, std::move(labels), detail::TableNeighbors{&table, config.max_neighbors});
}

}  // namespace facet
