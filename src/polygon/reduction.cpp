// Seed 001's data reduction of a raw mesh by the planar model (reduction.hpp).
#include "facet/polygon/reduction.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace facet::polygon {
namespace {

void SetReduction(MeshReduction& r) {
  r.reduction.reset();
  if (r.raw_triangles == 0) return;
  const double elements = static_cast<double>(r.polygons + r.unapproximated_triangles);
  r.reduction = 1.0 - elements / static_cast<double>(r.raw_triangles);
}

}  // namespace

MeshReduction ComputeMeshReduction(const TriangleMesh& raw, const std::vector<std::uint32_t>& vertex_labels,
                                   const std::vector<PlanarPolygon>& polygons) {
  if (vertex_labels.size() != raw.vertices.size())
    throw std::invalid_argument("ComputeMeshReduction: " + std::to_string(vertex_labels.size()) +
                                " vertex labels for a raw mesh of " + std::to_string(raw.vertices.size()) +
                                " vertices");
  std::uint32_t max_label = 0;
  for (const PlanarPolygon& p : polygons) max_label = std::max(max_label, p.plane_id);
  std::vector<char> modelled(static_cast<std::size_t>(max_label) + 1, 0);
  for (const PlanarPolygon& p : polygons) modelled[p.plane_id] = p.plane_id != 0 ? 1 : 0;

  MeshReduction r;
  r.raw_triangles = raw.triangles.size();
  r.polygons = polygons.size();
  for (const auto& t : raw.triangles) {
    if (t[0] >= vertex_labels.size() || t[1] >= vertex_labels.size() || t[2] >= vertex_labels.size())
      throw std::invalid_argument("ComputeMeshReduction: a raw triangle's vertex index is out of range");
    const std::uint32_t label = vertex_labels[t[0]];
    const bool approximated = label != 0 && label <= max_label && modelled[label] != 0 &&
                              vertex_labels[t[1]] == label && vertex_labels[t[2]] == label;
    if (!approximated) ++r.unapproximated_triangles;
  }
  SetReduction(r);
  return r;
}

MeshReduction CombineMeshReductions(const std::vector<MeshReduction>& parts, std::size_t polygons) {
  MeshReduction r;
  for (const MeshReduction& p : parts) {
    r.raw_triangles += p.raw_triangles;
    r.unapproximated_triangles += p.unapproximated_triangles;
  }
  r.polygons = polygons;
  SetReduction(r);
  return r;
}

}  // namespace facet::polygon
