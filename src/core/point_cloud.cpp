#include "facet/core/point_cloud.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace facet {

std::size_t FieldTypeSize(FieldType type) {
  switch (type) {
    case FieldType::kInt8:
    case FieldType::kUInt8: return 1;
    case FieldType::kInt16:
    case FieldType::kUInt16: return 2;
    case FieldType::kInt32:
    case FieldType::kUInt32:
    case FieldType::kFloat32: return 4;
    case FieldType::kFloat64: return 8;
  }
  return 0;
}

bool IsFloatingPoint(FieldType type) { return type == FieldType::kFloat32 || type == FieldType::kFloat64; }

PointCloud PointCloud::Unorganized(std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("PointCloud::Unorganized: " + std::to_string(n) + " points exceed 2^32-1");
  PointCloud c;
  c.points.assign(n, Eigen::Vector3f::Zero());
  c.width = static_cast<std::uint32_t>(n);
  c.height = 1;
  return c;
}

PointCloud PointCloud::Organized(std::uint32_t width, std::uint32_t height) {
  PointCloud c;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points.assign(static_cast<std::size_t>(width) * height, Eigen::Vector3f::Constant(nan));
  c.width = width;
  c.height = height;
  return c;
}

std::size_t PointCloud::CountValid() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < size(); ++i) n += IsValid(i) ? 1 : 0;
  return n;
}

BoundingBox PointCloud::Bounds() const {
  BoundingBox box;
  for (std::size_t i = 0; i < size(); ++i)
    if (IsValid(i)) box.Extend(points[i].cast<double>());
  return box;
}

const ExtraField* PointCloud::FindExtra(const std::string& name) const {
  for (const auto& f : extra)
    if (f.name == name) return &f;
  return nullptr;
}

ExtraField* PointCloud::FindExtra(const std::string& name) {
  for (auto& f : extra)
    if (f.name == name) return &f;
  return nullptr;
}

ExtraField& PointCloud::AddExtra(const std::string& name, FieldType type, std::uint32_t count) {
  if (count == 0) throw std::invalid_argument("PointCloud::AddExtra: field '" + name + "' with count 0");
  ExtraField* f = FindExtra(name);
  if (f == nullptr) f = &extra.emplace_back();
  f->name = name;
  f->type = type;
  f->count = count;
  f->values.assign(size() * count, 0.0);
  return *f;
}

std::vector<std::string> PointCloud::FieldNames() const {
  std::vector<std::string> names{"x", "y", "z"};
  if (HasIntensity()) names.emplace_back("intensity");
  if (HasNormals()) names.insert(names.end(), {"normal_x", "normal_y", "normal_z"});
  if (HasLabels()) names.emplace_back("label");
  if (HasRgba()) names.emplace_back("rgba");
  if (HasRing()) names.emplace_back("ring");
  if (HasTime()) names.emplace_back("time");
  for (const auto& f : extra) names.push_back(f.name);
  return names;
}

void PointCloud::CheckConsistent() const {
  const std::size_t n = size();
  auto check = [n](const char* field, std::size_t got) {
    if (got != 0 && got != n)
      throw std::invalid_argument(std::string("PointCloud.") + field + " has " + std::to_string(got) +
                                  " entries for " + std::to_string(n) + " points");
  };
  check("intensity", intensity.size());
  check("normals", normals.size());
  check("labels", labels.size());
  check("rgba", rgba.size());
  check("ring", ring.size());
  check("time", time.size());
  for (const auto& f : extra)
    if (f.values.size() != n * f.count)
      throw std::invalid_argument("PointCloud.extra '" + f.name + "' has " + std::to_string(f.values.size()) +
                                  " values for " + std::to_string(n) + " points × count " +
                                  std::to_string(f.count));
  if (static_cast<std::size_t>(width) * height != n)
    throw std::invalid_argument("PointCloud width " + std::to_string(width) + " × height " +
                                std::to_string(height) + " != " + std::to_string(n) + " points");
}

PointCloud PointCloud::Select(const std::vector<std::size_t>& indices) const {
  PointCloud out;
  out.frame_id = frame_id;
  out.sensor_pose = sensor_pose;
  auto pick = [&indices](const auto& src, auto& dst) {
    if (src.empty()) return;
    dst.reserve(indices.size());
    for (std::size_t i : indices) dst.push_back(src.at(i));
  };
  pick(points, out.points);
  pick(intensity, out.intensity);
  pick(normals, out.normals);
  pick(labels, out.labels);
  pick(rgba, out.rgba);
  pick(ring, out.ring);
  pick(time, out.time);
  for (const auto& f : extra) {
    ExtraField g{f.name, f.type, f.count, {}};
    g.values.reserve(indices.size() * f.count);
    for (std::size_t i : indices)
      for (std::uint32_t c = 0; c < f.count; ++c) g.values.push_back(f.values.at(i * f.count + c));
    out.extra.push_back(std::move(g));
  }
  out.width = static_cast<std::uint32_t>(out.points.size());
  out.height = 1;
  return out;
}

}  // namespace facet
