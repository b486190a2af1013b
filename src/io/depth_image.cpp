// 16-bit depth images + JSON intrinsics sidecar → organized clouds, and back.
#include "facet/io/depth_image.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "detail/file_name.hpp"

namespace facet::io {
namespace {

constexpr std::uint64_t kMaxSidecarBytes = 1u << 20;
constexpr std::uint64_t kMaxImageBytes = 1ull << 30;

bool IsPng(std::string_view b) {
  return b.size() >= 8 && b.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8);
}
bool IsTiff(std::string_view b) {
  return b.size() >= 4 &&
         (b.substr(0, 4) == std::string_view("II*\0", 4) || b.substr(0, 4) == std::string_view("MM\0*", 4));
}


double NumberKey(const nlohmann::json& j, const char* key, const std::string& file, bool required,
                 double fallback) {
  const auto it = j.find(key);
  if (it == j.end()) {
    if (required) throw FormatError::InFile(file, std::string("missing required key \"") + key + "\"");
    return fallback;
  }
  if (!it->is_number()) throw FormatError::InFile(file, std::string("key \"") + key + "\" is not a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) throw FormatError::InFile(file, std::string("key \"") + key + "\" is not finite");
  return v;
}

std::uint32_t SizeKey(const nlohmann::json& j, const char* key, const std::string& file) {
  const double v = NumberKey(j, key, file, false, 0.0);
  if (!(v >= 0.0 && v <= 1e6 && std::floor(v) == v))
    throw FormatError::InFile(file, std::string("key \"") + key + "\" must be an integer in [0, 1e6]");
  return static_cast<std::uint32_t>(v);
}

}  // namespace

Raster16 DecodeDepthRaster(std::string_view bytes, const std::string& name) {
  if (IsPng(bytes)) return DecodePng16(bytes, name);
  if (IsTiff(bytes)) return DecodeTiff16(bytes, name);
  throw FormatError::AtByte(name, 0, "neither a PNG nor a TIFF signature");
}

DepthImageMeta ReadDepthSidecar(const std::filesystem::path& json_path) {
  const std::string file = json_path.string();
  const std::string text = ReadWholeFile(json_path, kMaxSidecarBytes);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw FormatError::InFile(file, "not valid JSON");
  if (!j.is_object()) throw FormatError::InFile(file, "top level is not a JSON object");
  DepthImageMeta meta;
  CameraIntrinsics& k = meta.intrinsics;
  k.fx = NumberKey(j, "fx", file, true, 0.0);
  k.fy = NumberKey(j, "fy", file, true, 0.0);
  k.cx = NumberKey(j, "cx", file, true, 0.0);
  k.cy = NumberKey(j, "cy", file, true, 0.0);
  k.k1 = NumberKey(j, "k1", file, false, 0.0);
  k.k2 = NumberKey(j, "k2", file, false, 0.0);
  k.k3 = NumberKey(j, "k3", file, false, 0.0);
  k.p1 = NumberKey(j, "p1", file, false, 0.0);
  k.p2 = NumberKey(j, "p2", file, false, 0.0);
  k.width = SizeKey(j, "width", file);
  k.height = SizeKey(j, "height", file);
  if (!(k.fx > 0.0)) throw FormatError::InFile(file, "key \"fx\" must be > 0");
  if (!(k.fy > 0.0)) throw FormatError::InFile(file, "key \"fy\" must be > 0");
  meta.depth_scale_m = NumberKey(j, "depth_scale", file, false, 0.001);
  if (!(meta.depth_scale_m > 0.0)) throw FormatError::InFile(file, "key \"depth_scale\" must be > 0");
  if (const auto it = j.find("depth_type"); it != j.end()) {
    if (!it->is_string() || (*it != "z" && *it != "range"))
      throw FormatError::InFile(file, "key \"depth_type\" must be \"z\" or \"range\"");
    meta.radial = *it == "range";
  }
  return meta;
}

std::filesystem::path DepthSidecarPath(const std::filesystem::path& image_path) {
  std::filesystem::path appended = image_path;
  appended += ".json";
  std::filesystem::path replaced = image_path;
  replaced.replace_extension(".json");
  std::error_code ec;
  if (std::filesystem::exists(appended, ec)) return appended;
  if (std::filesystem::exists(replaced, ec)) return replaced;
  return appended;
}

PointCloud DepthRasterToCloud(const Raster16& raster, const DepthImageMeta& meta, const std::string& name) {
  CameraIntrinsics k = meta.intrinsics;
  if ((k.width != 0 && k.width != raster.width) || (k.height != 0 && k.height != raster.height))
    throw FormatError::InFile(name, "image is " + std::to_string(raster.width) + "x" +
                                        std::to_string(raster.height) + " but the intrinsics are for " +
                                        std::to_string(k.width) + "x" + std::to_string(k.height));
  k.width = raster.width;
  k.height = raster.height;
  Validate(k);
  if (!(meta.depth_scale_m > 0.0 && std::isfinite(meta.depth_scale_m)))
    throw std::invalid_argument("DepthImageMeta.depth_scale_m = " + std::to_string(meta.depth_scale_m) +
                                " must be > 0");
  PointCloud cloud = PointCloud::Organized(raster.width, raster.height);
  cloud.intrinsics = k;
  cloud.frame_id = "camera";
  for (std::uint32_t v = 0; v < raster.height; ++v) {
    for (std::uint32_t u = 0; u < raster.width; ++u) {
      const std::size_t i = cloud.Index(u, v);
      const std::uint16_t d = raster.pixels[i];
      if (d == 0) continue;  // no depth
      const double depth = static_cast<double>(d) * meta.depth_scale_m;
      const Eigen::Vector3d p =
          meta.radial ? k.BackProjectRange(u, v, depth) : k.BackProjectDepth(u, v, depth);
      cloud.points[i] = p.cast<float>();
    }
  }
  return cloud;
}

PointCloud ReadDepthImage(const std::filesystem::path& image_path, const DepthImageMeta& meta) {
  const std::string name = image_path.string();
  return DepthRasterToCloud(DecodeDepthRaster(ReadWholeFile(image_path, kMaxImageBytes), name), meta, name);
}

PointCloud ReadDepthImage(const std::filesystem::path& image_path) {
  return ReadDepthImage(image_path, ReadDepthSidecar(DepthSidecarPath(image_path)));
}

void WriteDepthImage(const std::filesystem::path& image_path, const PointCloud& cloud, double depth_scale_m) {
  if (!(depth_scale_m > 0.0 && std::isfinite(depth_scale_m)))
    throw std::invalid_argument("WriteDepthImage: depth_scale_m = " + std::to_string(depth_scale_m) +
                                " must be > 0");
  if (!cloud.intrinsics) throw std::invalid_argument("WriteDepthImage: the cloud carries no intrinsics");
  cloud.CheckConsistent();
  const CameraIntrinsics& k = *cloud.intrinsics;
  if (k.width != cloud.width || k.height != cloud.height)
    throw std::invalid_argument("WriteDepthImage: cloud is " + std::to_string(cloud.width) + "x" +
                                std::to_string(cloud.height) + ", intrinsics " + std::to_string(k.width) +
                                "x" + std::to_string(k.height));
  const std::string ext = detail::LowerExtension(image_path);
  const bool tiff = ext == ".tif" || ext == ".tiff";
  if (!tiff && ext != ".png")
    throw std::invalid_argument("WriteDepthImage: extension '" + ext + "' is not .png/.tif/.tiff");
  Raster16 raster;
  raster.width = cloud.width;
  raster.height = cloud.height;
  raster.pixels.assign(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    const double units = std::round(static_cast<double>(cloud.points[i].z()) / depth_scale_m);
    if (units >= 1.0 && units <= 65535.0) raster.pixels[i] = static_cast<std::uint16_t>(units);
  }
  WriteFileAtomically(image_path, tiff ? EncodeTiff16(raster) : EncodePng16(raster));
  nlohmann::json j = {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy},
                      {"cx", k.cx},       {"cy", k.cy},         {"k1", k.k1}, {"k2", k.k2},
                      {"k3", k.k3},       {"p1", k.p1},         {"p2", k.p2}, {"depth_scale", depth_scale_m},
                      {"depth_type", "z"}};
  std::filesystem::path sidecar = image_path;
  sidecar += ".json";
  WriteFileAtomically(sidecar, j.dump(2) + "\n");
}

}  // namespace facet::io
