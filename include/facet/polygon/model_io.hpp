#pragma once
/// \file Model outputs written by this module: Wavefront OBJ meshes and the polygons JSON
///   {"polygons":[{"plane_id":…,"normal":[…],"d":…,"outer":[[x,y,z],…],"holes":[[[x,y,z],…],…],
///     "area_m2":…},…]}
/// with rings in 3D on their plane, outer counter-clockwise seen from the normal, holes
/// clockwise. PLY meshes: facet::io::WritePly. All writes are atomic (io::WriteAtomically).
#include <filesystem>
#include <string>
#include <vector>

#include "facet/core/mesh.hpp"
#include "facet/polygon/outline.hpp"

namespace facet::polygon {

/// OBJ text: "v x y z r g b" (vertex colour from the first triangle's rgba that uses it, when
/// present), one group "g plane_<id>" per run of triangles with the same label, "f a b c" 1-based.
std::string EncodeObj(const TriangleMesh& mesh);
void WriteObj(const std::filesystem::path& path, const TriangleMesh& mesh);

std::string EncodePolygonsJson(const std::vector<PlanarPolygon>& polygons);
void WritePolygonsJson(const std::filesystem::path& path, const std::vector<PlanarPolygon>& polygons);

}  // namespace facet::polygon
