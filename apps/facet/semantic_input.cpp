#include "semantic_input.hpp"

#include <fstream>

#include "cli_common.hpp"
#include "facet/pipeline/run_config.hpp"
#include "facet/core/error.hpp"
#include "facet/io/cloud_io.hpp"
#include "facet/segmentation/region_growing.hpp"

namespace facet::cli {

namespace {

Eigen::Vector3d Vector3(const nlohmann::json& p, const char* key, const std::string& where, const std::string& file) {
  if (!p.contains(key)) throw FormatError::InFile(file, where + "." + key + ": missing (write the planes with facet planes -o)");
  const nlohmann::json& v = p.at(key);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw FormatError::InFile(file, where + "." + key + ": must be an array of 3 numbers");
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

semantic::ObservedScene ReadPlanesJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw FormatError::InFile(path, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("planes") || !j.at("planes").is_array())
    throw FormatError::InFile(path, "expected an object with a \"planes\" array");
  semantic::ObservedScene s;
  std::size_t k = 0;
  for (const nlohmann::json& p : j.at("planes")) {
    const std::string where = "planes[" + std::to_string(k++) + "]";
    if (!p.is_object()) throw FormatError::InFile(path, where + ": must be an object");
    semantic::PlaneObservation o;
    const Eigen::Vector3d n = Vector3(p, "normal", where, path);
    if (!n.allFinite() || std::abs(n.norm() - 1.0) > 1e-3)
      throw FormatError::InFile(path, where + ".normal: must be a unit vector");
    if (!p.contains("d") || !p.at("d").is_number()) throw FormatError::InFile(path, where + ".d: missing or not a number");
    if (!p.contains("points") || !p.at("points").is_number_unsigned())
      throw FormatError::InFile(path, where + ".points: missing or not a count");
    o.plane.normal = n.normalized();
    o.plane.d = p.at("d").get<double>();
    o.points = p.at("points").get<std::size_t>();
    o.centroid = Vector3(p, "centroid", where, path);
    if (p.contains("extent")) {
      const nlohmann::json& e = p.at("extent");
      if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number())
        throw FormatError::InFile(path, where + ".extent: must be [up_m, side_m]");
      o.extent = semantic::PlaneExtent{e[0].get<double>(), e[1].get<double>()};
    }
    if (!o.centroid.allFinite() || !std::isfinite(o.plane.d))
      throw FormatError::InFile(path, where + ": not finite");
    s.planes.push_back(o);
    s.points.emplace_back();
  }
  return s;
}

}  // namespace

semantic::Knowledge KnowledgeOption(const std::string& path) {
  if (path.empty()) return semantic::DefaultKnowledge();
  RequireInputFile(path);
  return semantic::LoadKnowledge(path);
}

Eigen::Vector3d UpOption(const std::string& text) {
  if (const auto up = pipeline::ParseUpAxis(text)) return *up;
  throw UsageError("--up must be X,Y,Z (three finite numbers, not all zero), got '" + text + "'");
}

SemanticInput ReadSemanticInput(const std::string& path, semantic::RelationConfig& relations, bool level) {
  RequireInputFile(path);
  SemanticInput in;
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".json" || ext == ".JSON") {
    in.scene = ReadPlanesJson(path);
    if (level) relations.up = semantic::LevelledUp(in.scene.planes, relations);
    return in;
  }
  in.cloud = io::ReadCloud(path);
  in.segmentation = GrowRegionsOrganized(*in.cloud, {});
  in.scene = semantic::ObserveScene(*in.cloud, *in.segmentation, relations);
  if (level) {
    relations.up = semantic::LevelledUp(in.scene.planes, relations);
    semantic::RemeasureExtents(in.scene, relations);
  }
  return in;
}

}  // namespace facet::cli
