#include "facet/pipeline/run_config.hpp"

#include <sstream>
#include <stdexcept>

#include "config_fields.hpp"
#include "facet/io/atomic_file.hpp"

namespace facet::pipeline {
namespace {

using detail::EnumNames;

constexpr EnumNames<SeedOrder, 2> kSeedOrders{
    {{SeedOrder::kFlattestFirst, "flattest-first"}, {SeedOrder::kRandom, "random"}}};
constexpr EnumNames<polygon::OutlineMethod, 2> kOutlines{
    {{polygon::OutlineMethod::kConcave, "concave"}, {polygon::OutlineMethod::kConvex, "convex"}}};
constexpr EnumNames<polygon::SurfaceKind, 2> kSurfaces{
    {{polygon::SurfaceKind::kPolygons, "polygons"}, {polygon::SurfaceKind::kQuadtree, "quadtree"}}};
constexpr EnumNames<registration::IcpMetric, 3> kMetrics{{{registration::IcpMetric::kPointToPlane, "point-to-plane"},
                                                          {registration::IcpMetric::kPointToPoint, "point-to-point"},
                                                          {registration::IcpMetric::kPlaneToPlane, "gicp"}}};
constexpr EnumNames<registration::RobustKernel, 3> kKernels{{{registration::RobustKernel::kHuber, "huber"},
                                                             {registration::RobustKernel::kTukey, "tukey"},
                                                             {registration::RobustKernel::kNone, "none"}}};

// Each Visit lists a struct's fields once; V is detail::FieldReader (C non-const) or
// detail::FieldWriter (C const).
template <typename V, typename C>
void VisitThresholds(V&& v, C& t) {
  v.Field("delta_m", t.delta_m);
  v.Field("epsilon_m2", t.epsilon_m2);
  v.Field("gamma_m", t.gamma_m);
  v.Field("theta", t.theta);
  v.Field("gamma_sigmas", t.gamma_sigmas);
  v.Field("epsilon_sigmas", t.epsilon_sigmas);
  v.Field("refit_fraction", t.refit_fraction);
  v.Finish();
}

template <typename V, typename C>
void VisitPlanes(V&& v, C& c) {
  v.Enum("method", c.method, kPlaneMethodNames);
  v.Enum("noise", c.noise, kNoiseSourceNames);
  v.Field("seed", c.seed);
  VisitThresholds(v.Child("thresholds"), c.thresholds);
  {
    auto g = v.Child("grow");
    g.Field("refine_boundaries", c.grow.refine_boundaries);
    g.Field("merge_coplanar", c.grow.merge_coplanar);
    g.Field("share_intersection_points", c.grow.share_intersection_points);
    g.Enum("seed_order", c.grow.seed_order, kSeedOrders);
    g.Field("cell_size_px", c.grow.cell_size_px);
    g.Field("max_neighbors", c.grow.max_neighbors);
    g.Finish();
  }
  {
    auto g = v.Child("grow_largest");
    g.Field("seeds_per_round", c.grow_largest.seeds_per_round);
    g.Field("max_failed_rounds", c.grow_largest.max_failed_rounds);
    g.Field("max_neighbors", c.grow_largest.max_neighbors);
    g.Field("refine_boundaries", c.grow_largest.refine_boundaries);
    g.Field("merge_coplanar", c.grow_largest.merge_coplanar);
    g.Finish();
  }
  {
    auto r = v.Child("ransac_icp");
    r.Field("epsilon_m", c.ransac_icp.epsilon_m);
    r.Field("min_points", c.ransac_icp.min_points);
    r.Field("icp_iterations", c.ransac_icp.icp_iterations);
    r.Field("neighbors", c.ransac_icp.neighbors);
    r.Field("min_local_support", c.ransac_icp.min_local_support);
    r.Field("epsilon_sigmas", c.ransac_icp.epsilon_sigmas);
    r.Finish();
  }
  v.Finish();
}

template <typename V, typename C>
void VisitPolygons(V&& v, C& c) {
  v.Field("enabled", c.enabled);
  v.Field("merge", c.merge);
  {
    auto o = v.Child("outline");
    o.Enum("method", c.outline.method, kOutlines);
    o.Field("noise_tolerance", c.outline.noise_tolerance);
    o.Field("footprint_pixels", c.outline.footprint_pixels);
    o.Field("max_simplify_pixels", c.outline.max_simplify_pixels);
    o.Field("simplify_pixels", c.outline.simplify_pixels);
    o.Field("simplify_sigmas", c.outline.simplify_sigmas);
    o.Field("min_tolerance_m", c.outline.min_tolerance_m);
    o.Field("min_polygon_area_m2", c.outline.min_polygon_area_m2);
    o.Field("min_hole_area_m2", c.outline.min_hole_area_m2);
    o.Field("grid_cell_factor", c.outline.grid_cell_factor);
    o.Field("grid_cell_m", c.outline.grid_cell_m);
    o.Field("max_grid_cells", c.outline.max_grid_cells);
    o.Finish();
  }
  {
    auto m = v.Child("mesh");
    m.Enum("surface", c.mesh.surface, kSurfaces);
    m.Finish();
  }
  {
    auto m = v.Child("merge_config");
    m.Field("max_angle_deg", c.merge_config.max_angle_deg);
    m.Field("max_offset_m", c.merge_config.max_offset_m);
    m.Field("max_merged_rms_m", c.merge_config.max_merged_rms_m);
    m.Finish();
  }
  v.Finish();
}

constexpr EnumNames<semantic::Optimizer, 3> kOptimizers{{{semantic::Optimizer::kLevenbergMarquardt, "lm"},
                                                          {semantic::Optimizer::kPowell, "powell"},
                                                          {semantic::Optimizer::kSimplex, "simplex"}}};

template <typename V, typename C>
void VisitLabels(V&& v, C& c) {
  v.Field("enabled", c.enabled);
  v.Field("knowledge", c.knowledge);
  v.Field("up", c.up);
  {
    auto r = v.Child("relations");
    r.Field("angle_tol_deg", c.relations.angle_tol_deg);
    r.Field("orientation_tol_deg", c.relations.orientation_tol_deg);
    r.Field("height_tol_m", c.relations.height_tol_m);
    r.Field("small_up_m", c.relations.small_up_m);
    r.Field("small_side_m", c.relations.small_side_m);
    r.Field("door_min_up_m", c.relations.door_min_up_m);
    r.Field("door_max_up_m", c.relations.door_max_up_m);
    r.Field("door_min_side_m", c.relations.door_min_side_m);
    r.Field("door_max_side_m", c.relations.door_max_side_m);
    r.Field("extent_trim", c.relations.extent_trim);
    r.Finish();
  }
  {
    auto l = v.Child("labelling");
    l.Field("max_nodes", c.labelling.max_nodes);
    l.Field("max_labellings", c.labelling.max_labellings);
    l.Field("max_planes", c.labelling.max_planes);
    l.Finish();
  }
  v.Field("refine", c.refine);
  {
    auto r = v.Child("refinement");
    r.Enum("optimizer", c.refinement.optimizer, kOptimizers);
    r.Field("constraint_weight", c.refinement.constraint_weight);
    r.Field("max_evaluations", c.refinement.max_evaluations);
    r.Field("relative_tolerance", c.refinement.relative_tolerance);
    r.Field("merge_angle_deg", c.refinement.merge.angle_deg);
    r.Field("merge_distance_m", c.refinement.merge.distance_m);
    r.Field("merge_gap_m", c.refinement.merge.gap_m);
    r.Finish();
  }
  v.Finish();
}

template <typename V, typename C>
void VisitSequence(V&& v, C& c) {
  v.Field("map_voxel_m", c.map_voxel_m);
  v.Field("max_frames", c.max_frames);
  auto i = v.Child("icp");
  i.Enum("metric", c.icp.metric, kMetrics);
  i.Field("max_correspondence_m", c.icp.max_correspondence_m);
  i.Field("adaptive_limit", c.icp.adaptive_limit);
  i.Field("adaptive_sigmas", c.icp.adaptive_sigmas);
  i.Field("min_correspondence_m", c.icp.min_correspondence_m);
  i.Enum("kernel", c.icp.kernel, kKernels);
  i.Field("kernel_scale_m", c.icp.kernel_scale_m);
  i.Field("max_iterations", c.icp.max_iterations);
  i.Field("normal_neighbors", c.icp.normal_neighbors);
  i.Field("source_voxel_m", c.icp.source_voxel_m);
  i.Field("min_overlap", c.icp.min_overlap);
  i.Field("degeneracy_ratio", c.icp.degeneracy_ratio);
  i.Finish();
  v.Finish();
}

template <typename V, typename C>
void VisitRun(V&& v, C& c) {
  {
    auto f = v.Child("filter");
    f.Field("enabled", c.filter.enabled);
    f.Field("amplitude", c.filter.filters.amplitude);
    f.Field("depth_edges", c.filter.filters.depth_edges);
    f.Field("median", c.filter.filters.median);
    f.Field("range_gate", c.filter.filters.range_gate);
    f.Finish();
  }
  VisitPlanes(v.Child("planes"), c.planes);
  VisitPolygons(v.Child("polygons"), c.polygons);
  VisitLabels(v.Child("labels"), c.labels);
  {
    auto f = v.Child("field");
    f.Field("enabled", c.field.enabled);
    f.Field("voxel_m", c.field.pipeline.grid.voxel_size_m);
    f.Field("close", c.field.pipeline.close);
    f.Field("open", c.field.pipeline.open);
    f.Field("min_points_per_voxel", c.field.pipeline.min_points_per_voxel);
    f.Finish();
  }
  {
    auto k = v.Child("classification");
    k.Field("enabled", c.classification.enabled);
    k.Field("model", c.classification.model);
    k.Finish();
  }
  {
    auto e = v.Child("evaluation");
    e.Field("truth_field", c.evaluation.truth_field);
    e.Field("tolerance", c.evaluation.tolerance);
    e.Finish();
  }
  VisitSequence(v.Child("sequence"), c.sequence);
  {
    auto r = v.Child("report");
    r.Field("enabled", c.report.enabled);
    r.Field("max_viewer_points", c.report.max_viewer_points);
    r.Finish();
  }
  v.Finish();
}

void Require(bool ok, const std::string& field, const std::string& rule) {
  if (!ok) throw std::invalid_argument("run config: " + field + " must be " + rule);
}

}  // namespace

std::optional<Eigen::Vector3d> ParseUpAxis(const std::string& text) {
  std::istringstream in(text);
  Eigen::Vector3d v;
  char c1 = 0, c2 = 0;
  if (!(in >> v.x() >> c1 >> v.y() >> c2 >> v.z()) || c1 != ',' || c2 != ',' || !(in >> std::ws).eof())
    return std::nullopt;
  if (!v.allFinite() || v.norm() < 1e-9) return std::nullopt;
  return v.normalized();
}

nlohmann::json RunConfigToJson(const RunConfig& config) {
  nlohmann::json j;
  VisitRun(detail::FieldWriter(j), config);
  return j;
}

nlohmann::json DefaultRunConfigJson() { return RunConfigToJson(RunConfig{}); }

RunConfig RunConfigFromJson(const nlohmann::json& json, const std::string& source) {
  RunConfig config;
  VisitRun(detail::FieldReader(json, "", source), config);
  Validate(config);
  return config;
}

RunConfig ReadRunConfig(const std::filesystem::path& path) {
  const std::string text = io::ReadWholeFile(path, 16u << 20);
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw FormatError(path.string(), "byte " + std::to_string(e.byte), "not valid JSON");
  }
  return RunConfigFromJson(json, path.string());
}

void Validate(const RunConfig& config) {
  Validate(config.planes.thresholds);
  GrowConfig grow = config.planes.grow;
  grow.thresholds = config.planes.thresholds;
  Validate(grow);
  GrowLargestConfig largest = config.planes.grow_largest;
  largest.thresholds = config.planes.thresholds;
  Validate(largest);
  Validate(config.planes.ransac_icp);
  polygon::Validate(config.polygons.outline);
  polygon::Validate(config.polygons.merge_config);
  registration::Validate(config.sequence.icp);
  field::Validate(config.field.pipeline);
  filter::Validate(config.filter.filters);
  semantic::Validate(config.labels.relations);
  semantic::Validate(config.labels.refinement);
  Require(config.labels.up == "auto" || ParseUpAxis(config.labels.up).has_value(), "labels.up",
          "\"auto\" or \"X,Y,Z\" (a non-zero vector)");
  Require(config.evaluation.tolerance > 0.5 && config.evaluation.tolerance <= 1.0, "evaluation.tolerance",
          "in (0.5, 1]");
  Require(!config.evaluation.truth_field.empty(), "evaluation.truth_field", "a field name");
  Require(!config.classification.enabled || !config.classification.model.empty(), "classification.model",
          "a model file (facet classify train) when classification.enabled");
  Require(config.sequence.map_voxel_m > 0.0, "sequence.map_voxel_m", "> 0");
  Require(config.sequence.max_frames >= 2, "sequence.max_frames", ">= 2");
  Require(config.report.max_viewer_points >= 1000, "report.max_viewer_points", ">= 1000");
}

}  // namespace facet::pipeline
