#include "facet/pipeline/polygon_stage.hpp"

#include <chrono>
#include <map>
#include <sstream>

#include "facet/polygon/raw_mesh.hpp"

namespace facet::pipeline {

PolygonStageResult BuildPolygonModel(const PointCloud& cloud, const SegmentationResult& segmentation,
                                     const PolygonStageConfig& config) {
  const auto start = std::chrono::steady_clock::now();
  PolygonStageResult r;
  for (const SegmentedPlane& p : segmentation.planes) r.planes.push_back(p.plane);
  r.labels = segmentation.labels;
  if (config.merge && cloud.organized()) {
    polygon::RegionMergeResult m = polygon::MergeCoplanarRegions(cloud, r.labels, r.planes, config.merge_config);
    r.labels = std::move(m.labels);
    r.planes = std::move(m.planes);
    r.merges = m.merges;
  }
  r.outlines = polygon::ExtractOutlines(cloud, r.labels, r.planes, config.outline);
  r.polygons = r.outlines.AllPolygons();
  r.mesh = polygon::BuildModelMesh(r.polygons, config.mesh);
  r.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  r.statistics = polygon::ComputeModelStatistics(cloud, r.labels, r.polygons, r.mesh);
  if (cloud.organized()) {
    const TriangleMesh raw = polygon::MeshOrganized(cloud);
    std::vector<std::uint32_t> vertex_labels;  // the raw mesh's vertices are the valid points, in order
    vertex_labels.reserve(raw.vertices.size());
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (cloud.IsValid(i)) vertex_labels.push_back(r.labels[i]);
    r.reduction = polygon::ComputeMeshReduction(raw, vertex_labels, r.polygons);
  } else {
    r.reduction.polygons = r.polygons.size();
  }
  return r;
}

nlohmann::json ModelJson(const PolygonStageResult& result) {
  std::map<std::string, std::size_t> statuses;
  std::size_t fallbacks = 0;
  for (const polygon::RegionOutline& region : result.outlines.regions) {
    ++statuses[polygon::ToString(region.status)];
    fallbacks += region.used_grid_fallback ? 1 : 0;
  }
  const polygon::ModelStatistics& s = result.statistics;
  nlohmann::json j = {{"polygons", s.polygons},
          {"vertices", s.vertices},
          {"triangles", s.triangles},
          {"regions", s.regions},
          {"merges", result.merges},
          {"input_points", s.input_points},
          {"modelled_points", s.modelled_points},
          {"compression_rate", s.compression_rate},
          {"rms_error_m", s.rms_distance_m},
          {"mean_error_m", s.mean_distance_m},
          {"max_error_m", s.max_distance_m},
          {"region_status", statuses},
          {"grid_fallbacks", fallbacks}};
  j.update(ReductionJson(result.reduction));
  return j;
}

nlohmann::json ReductionJson(const polygon::MeshReduction& reduction) {
  return {{"raw_triangles", reduction.raw_triangles},
          {"unapproximated_triangles", reduction.unapproximated_triangles},
          {"reduction", reduction.reduction ? nlohmann::json(*reduction.reduction) : nlohmann::json(nullptr)}};
}

std::string ReductionSummary(const polygon::MeshReduction& reduction) {
  if (!reduction.reduction) return {};
  std::ostringstream m;
  m << "raw mesh " << reduction.raw_triangles << " triangles, " << reduction.unapproximated_triangles
    << " not in a modelled plane: reduction " << *reduction.reduction << " (seed 001: 1 - (polygons + those) / raw)";
  return m.str();
}

}  // namespace facet::pipeline
