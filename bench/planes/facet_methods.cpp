// Facet's methods in the planes benchmark, with the CLI's defaults.
#include <chrono>
#include <memory>

#include "facet/segmentation/cell_growing.hpp"
#include "facet/segmentation/grow_largest.hpp"
#include "facet/segmentation/noise_estimation.hpp"
#include "facet/segmentation/ransac_icp.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "method.hpp"

namespace facet::bench {
namespace {

RangeNoiseModel NoiseOf(const BenchFrame& frame) {
  if (frame.sensor == "kinect") return RangeNoiseModel::Kinect();
  if (frame.sensor == "laser") return RangeNoiseModel::Laser();
  return RangeNoiseModel::TimeOfFlight();
}

template <class F>
MethodRun Timed(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  SegmentationResult r = f();
  const auto t1 = std::chrono::steady_clock::now();
  return {std::move(r.labels), std::chrono::duration<double, std::milli>(t1 - t0).count()};
}

}  // namespace

std::vector<Method> FacetMethods() {
  std::vector<Method> m;
  m.push_back({"facet grow (seed 000 thresholds)", false, false, [](const BenchFrame& f) {
                 return Timed([&] { return GrowRegionsOrganized(f.cloud); });
               }});
  // The cell-level grower with one workspace kept across frames and rounds (its steady state).
  auto workspace = std::make_shared<CellGrowWorkspace>();
  m.push_back({"facet grow cells (seed 000 thresholds)", true, false, [workspace](const BenchFrame& f) {
                 GrowConfig c;
                 c.grow_cells = true;
                 return Timed([&] { return GrowRegionsCells(f.cloud, c, *workspace); });
               }});
  m.push_back({"facet grow cells noise-aware (sensor's model)", true, false, [workspace](const BenchFrame& f) {
                 GrowConfig c;
                 c.grow_cells = true;
                 c.thresholds.noise_aware = true;
                 c.thresholds.noise = NoiseOf(f);
                 return Timed([&] { return GrowRegionsCells(f.cloud, c, *workspace); });
               }});
  m.push_back({"facet grow noise-aware (sensor's model)", false, false, [](const BenchFrame& f) {
                 GrowConfig c;
                 c.thresholds.noise_aware = true;
                 c.thresholds.noise = NoiseOf(f);
                 return Timed([&] { return GrowRegionsOrganized(f.cloud, c); });
               }});
  m.push_back({"facet grow estimated noise", false, false, [](const BenchFrame& f) {
                 return Timed([&] {
                   GrowConfig c;
                   const NoiseEstimate e = EstimateRangeNoise(f.cloud);  // timed: part of the work
                   c.thresholds.noise_aware = e.valid;
                   c.thresholds.noise = e.model;
                   return GrowRegionsOrganized(f.cloud, c);
                 });
               }});
  m.push_back({"facet ransac-icp noise-aware", false, true, [](const BenchFrame& f) {
                 RansacIcpConfig c;
                 c.noise_aware = true;
                 c.noise = NoiseOf(f);
                 return Timed([&] { return ExtractPlanesRansacIcp(f.cloud, c); });
               }});
  return m;
}

}  // namespace facet::bench
