#include "viewer_scene.hpp"

#include <cstdio>
#include <cstring>
#include <map>

#include "facet/classify/label_map.hpp"
#include "facet/io/label_image.hpp"

namespace facet::pipeline::detail {
namespace {

template <typename T>
std::string Bytes(const std::vector<T>& values) {
  std::string out(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(out.data(), values.data(), out.size());
  return out;  // little-endian on every platform Facet builds on (x86-64, arm64)
}

nlohmann::json Legend(const std::vector<std::uint32_t>& ids, const std::string& prefix, const std::string& zero_name) {
  std::map<std::uint32_t, std::size_t> counts;
  for (std::uint32_t id : ids) ++counts[id];
  nlohmann::json legend = nlohmann::json::array();
  for (const auto& [id, count] : counts)
    legend.push_back({{"id", id}, {"name", id == 0 ? zero_name : prefix + " " + std::to_string(id)},
                      {"colour", LabelHex(id)}, {"count", count}});
  return legend;
}

// A typical spacing of the shown points, for the point size: the bounding-box diagonal over √n.
double PointSize(const std::vector<float>& xyz) {
  if (xyz.size() < 6) return 0.01;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) {
    const Eigen::Vector3f p(xyz[i], xyz[i + 1], xyz[i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double n = static_cast<double>(xyz.size() / 3);
  return std::max(1e-3, 0.7 * static_cast<double>((hi - lo).norm()) / std::sqrt(n));
}

}  // namespace

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (static_cast<std::uint8_t>(bytes[i]) << 16) | (static_cast<std::uint8_t>(bytes[i + 1]) << 8) |
                            static_cast<std::uint8_t>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string LabelHex(std::uint32_t label) {
  const auto c = io::LabelColour(label, true);
  char text[8];
  std::snprintf(text, sizeof(text), "#%02x%02x%02x", c[0], c[1], c[2]);
  return text;
}

nlohmann::json BuildViewerScene(const RunContext& ctx, std::size_t max_points) {
  nlohmann::json scene;
  const PointCloud& cloud = ctx.cloud;
  std::vector<std::size_t> shown;
  const std::size_t valid = cloud.CountValid();
  const std::size_t stride = valid > max_points ? (valid + max_points - 1) / max_points : 1;
  for (std::size_t i = 0, k = 0; i < cloud.size(); ++i)
    if (cloud.IsValid(i) && k++ % stride == 0) shown.push_back(i);
  std::vector<float> xyz;
  xyz.reserve(shown.size() * 3);
  for (std::size_t i : shown)
    for (int a = 0; a < 3; ++a) xyz.push_back(cloud.points[i][a]);
  nlohmann::json fields = nlohmann::json::object();
  nlohmann::json legend = nlohmann::json::object();
  nlohmann::json modes = nlohmann::json::array();
  if (ctx.planes) {
    std::vector<std::uint32_t> plane;
    for (std::size_t i : shown) plane.push_back(ctx.planes->segmentation.labels[i]);
    fields["plane"] = Base64(Bytes(plane));
    legend["plane"] = Legend(plane, "plane", "unexplained");
    modes.push_back("plane");
  }
  if (ctx.planes && ctx.knowledge && !ctx.plane_labels.empty()) {
    // Label ids shifted by one (0: unexplained point); the mesh maps plane -> label.
    const auto label_of_plane = [&](std::uint32_t plane) -> std::uint32_t {
      return plane >= 1 && plane <= ctx.plane_labels.size() ? static_cast<std::uint32_t>(ctx.plane_labels[plane - 1] + 1) : 0u;
    };
    std::vector<std::uint32_t> label;
    std::map<std::uint32_t, std::size_t> counts;
    for (std::size_t i : shown) {
      label.push_back(label_of_plane(ctx.planes->segmentation.labels[i]));
      ++counts[label.back()];
    }
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& [id, count] : counts) {
      const std::string name = id == 0 ? "unexplained" : ctx.knowledge->LabelName(id - 1);
      entries.push_back({{"id", id}, {"name", name}, {"colour", id == 0 ? LabelHex(0) : SemanticLabelHex(name, id - 1)},
                         {"count", count}});
    }
    fields["label"] = Base64(Bytes(label));
    legend["label"] = entries;
    nlohmann::json plane_label = nlohmann::json::object();
    for (std::uint32_t k = 1; k <= ctx.plane_labels.size(); ++k) plane_label[std::to_string(k)] = label_of_plane(k);
    scene["plane_label"] = plane_label;
    modes.push_back("label");
  }
  if (ctx.classes) {
    std::vector<std::uint32_t> cls;
    std::map<std::uint32_t, std::size_t> counts;
    for (std::size_t i : shown) {
      cls.push_back((*ctx.classes)[i]);
      ++counts[cls.back()];
    }
    static const char* kColours[] = {"#9a9a9a", "#3cb44b", "#4363d8", "#f58231"};  // none, vegetation, surface, linear
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& [id, count] : counts)
      entries.push_back({{"id", id}, {"name", id == 0 ? std::string("unclassified") : classify::ClassName(id)},
                         {"colour", kColours[std::min<std::uint32_t>(id, 3)]}, {"count", count}});
    fields["class"] = Base64(Bytes(cls));
    legend["class"] = entries;
    modes.push_back("class");
  }
  if (ctx.truth) {
    std::vector<std::uint32_t> truth;
    for (std::size_t i : shown) truth.push_back((*ctx.truth)[i]);
    fields["truth"] = Base64(Bytes(truth));
    legend["truth"] = Legend(truth, "true plane", "no plane");
    modes.push_back("truth");
  }
  modes.push_back("height");
  scene["points"] = {{"count", shown.size()}, {"size_m", PointSize(xyz)}, {"xyz", Base64(Bytes(xyz))},
                     {"fields", fields}, {"subsampled_from", valid}};
  if (ctx.model && !ctx.model->mesh.triangles.empty()) {
    const TriangleMesh& m = ctx.model->mesh;
    std::vector<float> positions;
    for (const Eigen::Vector3f& v : m.vertices.points)
      for (int a = 0; a < 3; ++a) positions.push_back(v[a]);
    std::vector<std::uint32_t> indices;
    for (const auto& t : m.triangles) indices.insert(indices.end(), t.begin(), t.end());
    std::vector<std::uint32_t> triangle_plane = m.triangle_labels;
    triangle_plane.resize(m.triangles.size(), 0);
    scene["mesh"] = {{"triangles", m.triangles.size()}, {"positions", Base64(Bytes(positions))},
                     {"indices", Base64(Bytes(indices))}, {"triangle_plane", Base64(Bytes(triangle_plane))}};
  }
  nlohmann::json trajectories = nlohmann::json::array();
  for (const Trajectory& t : ctx.trajectories) {
    std::vector<double> p;
    for (const Eigen::Vector3d& q : t.positions) p.insert(p.end(), {q.x(), q.y(), q.z()});
    trajectories.push_back({{"name", t.name}, {"colour", t.colour}, {"xyz", p}});
  }
  scene["trajectories"] = trajectories;
  scene["legend"] = legend;
  scene["modes"] = modes;
  // Camera frames: x right, y down, z forward, so up is −y; other clouds are z-up.
  scene["up"] = ctx.camera_frames ? nlohmann::json{0, -1, 0} : nlohmann::json{0, 0, 1};
  return scene;
}

}  // namespace facet::pipeline::detail
