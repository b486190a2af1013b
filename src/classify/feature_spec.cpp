#include <iterator>
#include <stdexcept>

#include "facet/classify/classifier.hpp"

namespace facet::classify {

std::string ToString(ScaleMethod m) {
  switch (m) {
    case ScaleMethod::kAdaptive:
      return "adaptive";
    case ScaleMethod::kFixed:
      return "fixed";
    case ScaleMethod::kMultiScale:
      return "multi";
    case ScaleMethod::kAdaptiveGrid:
      return "adaptive-grid";
    case ScaleMethod::kMultiJoint:
      return "multi-joint";
  }
  return "unknown";
}

ScaleMethod ParseScaleMethod(const std::string& text) {
  for (ScaleMethod m : {ScaleMethod::kAdaptive, ScaleMethod::kFixed, ScaleMethod::kMultiScale,
                        ScaleMethod::kAdaptiveGrid, ScaleMethod::kMultiJoint})
    if (text == ToString(m)) return m;
  throw std::invalid_argument(
      "scale method must be adaptive, adaptive-grid, fixed, multi or multi-joint, got '" + text + "'");
}

std::string ToString(NeighborhoodMode m) { return m == NeighborhoodMode::kGrid ? "grid" : "exact"; }

NeighborhoodMode ParseNeighborhoodMode(const std::string& text) {
  if (text == "exact") return NeighborhoodMode::kExact;
  if (text == "grid") return NeighborhoodMode::kGrid;
  throw std::invalid_argument("neighborhoods must be 'exact' or 'grid', got '" + text + "'");
}

bool UsesRadii(ScaleMethod m) {
  return m == ScaleMethod::kMultiScale || m == ScaleMethod::kMultiJoint || m == ScaleMethod::kAdaptiveGrid;
}

void Validate(const FeatureSpec& spec) {
  Validate(spec.selection);
  Validate(spec.fixed);
  Validate(spec.grid);
  if (UsesRadii(spec.method)) {
    if (spec.multi_radii_m.empty() || spec.multi_radii_m.size() > 64)
      throw std::invalid_argument("FeatureSpec.multi_radii_m: needs 1..64 radii");
    for (double r : spec.multi_radii_m)
      if (!(r > 0) || !std::isfinite(r))
        throw std::invalid_argument("FeatureSpec.multi_radii_m: radius " + std::to_string(r) +
                                    " must be > 0");
  }
}

std::size_t ClassifierCount(const FeatureSpec& spec) {
  return UsesRadii(spec.method) ? spec.multi_radii_m.size() : 1;
}

std::vector<ScaleSelectionResult> ComputeScales(const PointCloud& cloud, const search::KdTree& tree,
                                                const std::vector<std::size_t>& queries,
                                                const FeatureSpec& spec) {
  Validate(spec);
  const bool grid = spec.neighborhoods == NeighborhoodMode::kGrid;
  const auto adaptive = [&] {
    return grid ? GridSelectScales(cloud, queries, spec.selection, spec.grid)
                : SelectScales(cloud, queries, spec.selection);
  };
  const auto radii = [&](const std::vector<double>& r) {
    return grid ? GridMultiRadiusScales(cloud, queries, r, spec.fixed, spec.grid)
                : MultiRadiusScales(cloud, tree, queries, r, spec.fixed);
  };
  std::vector<ScaleSelectionResult> out;
  switch (spec.method) {
    case ScaleMethod::kAdaptive:
      out.push_back(adaptive());
      break;
    case ScaleMethod::kFixed:
      out = radii({spec.fixed.radius_m});
      break;
    case ScaleMethod::kAdaptiveGrid:
      out.push_back(adaptive());
      [[fallthrough]];
    case ScaleMethod::kMultiScale:
    case ScaleMethod::kMultiJoint: {
      auto per_radius = radii(spec.multi_radii_m);
      std::move(per_radius.begin(), per_radius.end(), std::back_inserter(out));
      break;
    }
  }
  return out;
}

std::vector<ScaleSelectionResult> ComputeScales(const PointCloud& cloud, const std::vector<std::size_t>& queries,
                                                const FeatureSpec& spec) {
  // The tree serves the fixed radii only: the grid has its own cells, the adaptive scale selection
  // its own search (SelectScales).
  if (spec.neighborhoods == NeighborhoodMode::kGrid || spec.method == ScaleMethod::kAdaptive)
    return ComputeScales(cloud, search::KdTree(PointCloud{}), queries, spec);
  const search::KdTree tree(cloud);
  return ComputeScales(cloud, tree, queries, spec);
}

}  // namespace facet::classify
