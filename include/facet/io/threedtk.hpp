#pragma once
/// \file 3DTK (slam6d) scan files: `.3d` (ASCII `x y z [reflectance]` per line, centimetres,
/// left-handed: x right, y up, z forward; an optional `W x H` first line), `.pose` (two lines:
/// x y z [cm], rx ry rz Euler angles [deg]) and `.frames` (per line a column-major 4×4 matrix, cm,
/// then a type flag).
///
/// Facet converts to its own convention on read (metres, right-handed, x forward, y left, z up):
///   x = z_3dtk / 100, y = −x_3dtk / 100, z = y_3dtk / 100,
/// and back on write. Poses are converted the same way (T' = C T C⁻¹, C the axis change).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"

namespace facet::io {

PointCloud Read3dtkScan(const std::filesystem::path& path);
PointCloud Parse3dtkScan(std::string_view bytes, const std::string& name);
void Write3dtkScan(const std::filesystem::path& path, const PointCloud& cloud);

/// Scan pose (world ← scan) in Facet's convention.
Pose3 Read3dtkPose(const std::filesystem::path& path);
Pose3 Parse3dtkPose(std::string_view bytes, const std::string& name);
void Write3dtkPose(const std::filesystem::path& path, const Pose3& pose);

/// One pose per line of a `.frames` file (the last is slam6d's final estimate).
std::vector<Pose3> Read3dtkFrames(const std::filesystem::path& path);
std::vector<Pose3> Parse3dtkFrames(std::string_view bytes, const std::string& name);
void Write3dtkFrames(const std::filesystem::path& path, const std::vector<Pose3>& poses);

}  // namespace facet::io
