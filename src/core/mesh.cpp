#include "facet/core/mesh.hpp"

#include <stdexcept>
#include <string>

namespace facet {

void TriangleMesh::CheckConsistent() const {
  vertices.CheckConsistent();
  const std::size_t n = vertices.size();
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (std::uint32_t v : triangles[t])
      if (v >= n)
        throw std::invalid_argument("TriangleMesh triangle " + std::to_string(t) + " uses vertex " +
                                    std::to_string(v) + " of " + std::to_string(n));
  if (!triangle_rgba.empty() && triangle_rgba.size() != triangles.size())
    throw std::invalid_argument("TriangleMesh.triangle_rgba size != triangle count");
  if (!triangle_labels.empty() && triangle_labels.size() != triangles.size())
    throw std::invalid_argument("TriangleMesh.triangle_labels size != triangle count");
}

}  // namespace facet
