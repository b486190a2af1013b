#pragma once
/// \file The one point-cloud type of Facet.
///
/// Storage is float (metres); accumulations elsewhere use double. A cloud is organized when
/// height > 1: point (u = column, v = row) is index v·width + u and invalid points are NaN.
/// Optional per-point fields are either empty or hold exactly one entry per point (CheckConsistent
/// enforces it). Fields without a dedicated member (ground truth ids, curvature, anything a PCD
/// file carries) live in `extra`, which keeps their name, element type and count so that a
/// read-write round trip preserves them.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "facet/core/intrinsics.hpp"
#include "facet/core/pose.hpp"

namespace facet {

/// Element type of a stored field (PCD TYPE/SIZE, PLY property types).
enum class FieldType : std::uint8_t { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

/// Bytes per element of a FieldType.
std::size_t FieldTypeSize(FieldType type);
/// True for kFloat32 / kFloat64.
bool IsFloatingPoint(FieldType type);

/// A named per-point field that has no dedicated member. values.size() == size() * count;
/// values of point i are values[i*count .. i*count+count-1]. double holds every 32-bit integer
/// exactly.
struct ExtraField {
  std::string name;
  FieldType type = FieldType::kFloat32;
  std::uint32_t count = 1;
  std::vector<double> values;
};

/// Axis-aligned bounds of the valid points; empty() when there is none.
struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  bool empty() const { return !(min.x() <= max.x()); }
  void Extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
};

/// All three coordinates finite: a point's validity (PointCloud::IsValid), and a normal's. Inline:
/// Eigen's allFinite() stays an out-of-line call in hot loops under GCC (about 29 instructions).
inline bool IsFinite(const Eigen::Vector3f& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

struct PointCloud {
  std::vector<Eigen::Vector3f> points;  ///< [m], in frame `frame_id`; NaN = invalid
  std::uint32_t width = 0;              ///< points per row (== size() when unorganized)
  std::uint32_t height = 1;             ///< rows; > 1 means organized

  std::vector<float> intensity;             ///< intensity or ToF amplitude [sensor units]
  std::vector<Eigen::Vector3f> normals;     ///< unit normals, NaN where unknown
  std::vector<std::uint32_t> labels;        ///< segment / class label, 0 = none
  std::vector<std::uint32_t> rgba;          ///< packed 0xAARRGGBB
  std::vector<std::uint16_t> ring;          ///< laser ring / scan line index
  std::vector<float> time;                  ///< [s] relative to the frame's time stamp
  std::vector<ExtraField> extra;            ///< any other field, see ExtraField

  std::string frame_id = "sensor";          ///< name of the frame the points are given in
  Pose3 sensor_pose;                        ///< T_frame_sensor (PCD VIEWPOINT)
  std::optional<CameraIntrinsics> intrinsics;  ///< set for range images from a camera

  /// An unorganized cloud of n points at the origin.
  static PointCloud Unorganized(std::size_t n);
  /// An organized W×H cloud with every point invalid (NaN).
  static PointCloud Organized(std::uint32_t width, std::uint32_t height);

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool organized() const { return height > 1; }
  /// Index of pixel (u = column, v = row) of an organized cloud.
  std::size_t Index(std::uint32_t u, std::uint32_t v) const { return static_cast<std::size_t>(v) * width + u; }
  const Eigen::Vector3f& At(std::uint32_t u, std::uint32_t v) const { return points[Index(u, v)]; }
  /// True when all three coordinates are finite (IsFinite; inline: every module's per-point loops call it).
  bool IsValid(std::size_t i) const { return IsFinite(points[i]); }
  std::size_t CountValid() const;
  BoundingBox Bounds() const;

  bool HasIntensity() const { return !intensity.empty(); }
  bool HasNormals() const { return !normals.empty(); }
  bool HasLabels() const { return !labels.empty(); }
  bool HasRgba() const { return !rgba.empty(); }
  bool HasRing() const { return !ring.empty(); }
  bool HasTime() const { return !time.empty(); }

  /// The extra field of that name, or nullptr.
  const ExtraField* FindExtra(const std::string& name) const;
  ExtraField* FindExtra(const std::string& name);
  /// Adds (or replaces) an extra field filled with zeros.
  ExtraField& AddExtra(const std::string& name, FieldType type, std::uint32_t count = 1);

  /// Names of every present field, in the order writers emit them: x y z, then intensity,
  /// normal_x normal_y normal_z, label, rgba, ring, time, then the extra fields.
  std::vector<std::string> FieldNames() const;

  /// Throws std::invalid_argument naming the field whose size disagrees with size(), or when
  /// width·height != size().
  void CheckConsistent() const;

  /// Keeps the points whose index is listed, in that order; the result is unorganized.
  PointCloud Select(const std::vector<std::size_t>& indices) const;
};

}  // namespace facet
