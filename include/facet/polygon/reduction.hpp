#pragma once
/// \file Seed 001 §4's data reduction: the raw mesh of its corridor (163,336 triangles) became 868
/// polygons plus the 24,996 raw triangles "that could not be approximated by larger planar
/// structures", a reduction by 1 − (868 + 24,996) / 163,336 = 84 %. A raw triangle is approximated
/// here when its three vertices carry the same plane label and that plane has at least one polygon
/// in the model; the model's elements are its polygons plus the raw triangles left over.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "facet/core/mesh.hpp"
#include "facet/polygon/outline.hpp"

namespace facet::polygon {

struct MeshReduction {
  std::size_t raw_triangles = 0;             ///< triangles of the raw mesh
  std::size_t unapproximated_triangles = 0;  ///< raw triangles not inside one modelled plane
  std::size_t polygons = 0;                  ///< polygons of the model
  /// 1 − (polygons + unapproximated_triangles) / raw_triangles; empty without raw triangles (e.g.
  /// an unorganized cloud, which has no raw mesh). Negative when the model has more elements than
  /// the raw mesh had triangles.
  std::optional<double> reduction;
};

/// The counts of one raw mesh: `vertex_labels[v]` is the plane label of raw vertex v (0 = none),
/// `polygons` the model's polygons of the same data (their plane_id say which labels are
/// modelled). Throws std::invalid_argument when vertex_labels and the mesh's vertices differ in size.
MeshReduction ComputeMeshReduction(const TriangleMesh& raw, const std::vector<std::uint32_t>& vertex_labels,
                                   const std::vector<PlanarPolygon>& polygons);

/// The sum over several raw meshes (frames of a map) with `polygons` the model's polygons after
/// merging across them: raw and unapproximated triangles add up, the polygons are the merged count.
MeshReduction CombineMeshReductions(const std::vector<MeshReduction>& parts, std::size_t polygons);

}  // namespace facet::polygon
