// Format dispatch by file extension (and by magic bytes when the extension says nothing).
#include "facet/io/cloud_io.hpp"

#include "facet/core/intrinsics_estimation.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <stdexcept>

#include "facet/core/error.hpp"
#include "facet/io/depth_image.hpp"
#include "facet/io/pcd.hpp"
#include "facet/io/ply.hpp"
#include "facet/io/text_formats.hpp"
#include "facet/io/threedtk.hpp"
#include "detail/file_name.hpp"

namespace facet::io {
namespace {

struct FormatEntry {
  const char* extension;
  const char* format;
};

constexpr FormatEntry kFormats[] = {
    {".pcd", "pcd"},         {".ply", "ply"},        {".xyz", "xyz"},       {".txt", "xyz"},
    {".csv", "csv"},         {".bin", "kitti-bin"},  {".3d", "3dtk"},       {".xyz_label_conf", "oakland"},
    {".dat", "sr4000"},      {".png", "depth-png"},  {".tif", "depth-tiff"}, {".tiff", "depth-tiff"},
};


// "pcd" / "ply" from the first bytes of the file, or empty.
std::string SniffFormat(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  char head[64] = {};
  in.read(head, sizeof(head));
  const std::string_view h(head, static_cast<std::size_t>(in.gcount()));
  if (h.starts_with("ply\n") || h.starts_with("ply\r\n")) return "ply";
  if (h.starts_with("# .PCD") || h.starts_with("VERSION") || h.starts_with("FIELDS")) return "pcd";
  return {};
}

}  // namespace

std::string FormatOf(const std::filesystem::path& path) {
  const std::string ext = detail::LowerExtension(path);
  for (const FormatEntry& f : kFormats)
    if (ext == f.extension) return f.format;
  throw FormatError::InFile(path.string(), "unknown point cloud file extension '" + ext +
                                               "' (known: .pcd .ply .xyz .txt .csv .bin .3d .xyz_label_conf .dat "
                                               ".png .tif .tiff)");
}

std::vector<std::string> WritableFormats() {
  return {"pcd", "ply", "xyz", "csv", "kitti-bin", "3dtk", "depth-png", "depth-tiff"};
}

PointCloud ReadCloud(const std::filesystem::path& path) {
  std::string format;
  try {
    format = FormatOf(path);
  } catch (const FormatError&) {
    format = SniffFormat(path);
    if (format.empty()) throw;
  }
  if (format == "pcd") return ReadPcd(path);
  if (format == "ply") return ReadPly(path);
  if (format == "xyz" || format == "csv") return ReadXyz(path);
  if (format == "kitti-bin") return ReadKittiBin(path);
  if (format == "3dtk") return Read3dtkScan(path);
  if (format == "oakland") return ReadOakland(path);
  if (format == "sr4000") return ReadSr4000(path);
  return ReadDepthImage(path);  // depth-png, depth-tiff
}

void WriteCloud(const std::filesystem::path& path, const PointCloud& cloud) {
  const std::string format = FormatOf(path);
  if (format == "pcd") return WritePcd(path, cloud, PcdEncoding::kBinaryCompressed);
  if (format == "ply") return WritePly(path, cloud, PlyEncoding::kBinaryLittleEndian);
  if (format == "xyz" || format == "csv") return WriteXyz(path, cloud);
  if (format == "kitti-bin") return WriteKittiBin(path, cloud);
  if (format == "3dtk") return Write3dtkScan(path, cloud);
  if (format == "depth-png" || format == "depth-tiff") {
    if (!cloud.organized())
      throw std::invalid_argument("WriteCloud " + path.string() + ": a depth image needs an organized cloud");
    if (cloud.intrinsics) return WriteDepthImage(path, cloud);
    // PCD and PLY carry no intrinsics: recover them when the points follow a pinhole projection.
    const auto estimate = EstimatePinholeIntrinsics(cloud);
    if (!estimate)
      throw std::invalid_argument("WriteCloud " + path.string() +
                                  ": the cloud carries no intrinsics and its points do not follow a pinhole "
                                  "projection, so it cannot be stored as a depth image");
    PointCloud with = cloud;
    with.intrinsics = estimate->intrinsics;
    return WriteDepthImage(path, with);
  }
  throw std::invalid_argument("WriteCloud " + path.string() + ": format '" + format +
                              "' is read-only (writable: pcd ply xyz csv kitti-bin 3dtk depth-png depth-tiff)");
}

}  // namespace facet::io
