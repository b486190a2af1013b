#pragma once
/// \file Format dispatch: choose a reader or writer by file extension (and, for reading, by
/// content where the extension is ambiguous).
#include <filesystem>
#include <string>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::io {

/// Short format name for a path: "pcd", "ply", "xyz", "csv", "kitti-bin", "3dtk", "oakland",
/// "sr4000", "depth-png", "depth-tiff"; throws FormatError when the extension is unknown.
std::string FormatOf(const std::filesystem::path& path);
/// Formats that WriteCloud accepts.
std::vector<std::string> WritableFormats();

/// Reads any supported point format.
PointCloud ReadCloud(const std::filesystem::path& path);
/// Writes by extension (.pcd binary_compressed, .ply binary, .xyz/.txt/.csv, .bin KITTI, .3d,
/// .png/.tif/.tiff depth with sidecar when the cloud is organized with intrinsics).
void WriteCloud(const std::filesystem::path& path, const PointCloud& cloud);

}  // namespace facet::io
