#pragma once
// Helpers for the PCD / PLY tests: a cloud carrying every field kind, bitwise comparison and
// FormatError expectations.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "facet/core/error.hpp"
#include "facet/core/point_cloud.hpp"
#include "support/format_error.hpp"

namespace facet::io::testing {

/// Same bits, or both NaN when `nan_payload` is false (text encodings print every NaN as "nan").
inline bool SameFloat(float a, float b, bool nan_payload = true) {
  if (!nan_payload && std::isnan(a) && std::isnan(b)) return true;
  return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

inline bool SameDouble(double a, double b, bool nan_payload = true) {
  if (!nan_payload && std::isnan(a) && std::isnan(b)) return true;
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// Every field of b equals a's, bit for bit (NaN payloads only when `nan_payload`).
inline void ExpectSameCloud(const PointCloud& a, const PointCloud& b, bool nan_payload = true) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  ASSERT_EQ(a.intensity.size(), b.intensity.size());
  ASSERT_EQ(a.normals.size(), b.normals.size());
  ASSERT_EQ(a.time.size(), b.time.size());
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.ring, b.ring);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      bad += SameFloat(a.points[i][d], b.points[i][d], nan_payload) ? 0 : 1;
      if (!a.normals.empty()) bad += SameFloat(a.normals[i][d], b.normals[i][d], nan_payload) ? 0 : 1;
    }
    if (!a.intensity.empty()) bad += SameFloat(a.intensity[i], b.intensity[i], nan_payload) ? 0 : 1;
    if (!a.time.empty()) bad += SameFloat(a.time[i], b.time[i], nan_payload) ? 0 : 1;
  }
  EXPECT_EQ(bad, 0u) << "values differ";
  ASSERT_EQ(a.extra.size(), b.extra.size());
  for (std::size_t e = 0; e < a.extra.size(); ++e) {
    const ExtraField& fa = a.extra[e];
    const ExtraField& fb = b.extra[e];
    EXPECT_EQ(fa.name, fb.name);
    EXPECT_EQ(fa.type, fb.type) << fa.name;
    EXPECT_EQ(fa.count, fb.count) << fa.name;
    ASSERT_EQ(fa.values.size(), fb.values.size()) << fa.name;
    std::size_t diff = 0;
    for (std::size_t v = 0; v < fa.values.size(); ++v) diff += SameDouble(fa.values[v], fb.values[v], nan_payload) ? 0 : 1;
    EXPECT_EQ(diff, 0u) << fa.name;
  }
}

/// A cloud with every dedicated field, NaN points and normals, and extra fields of several
/// integer and float types (one with COUNT 3); organized 7×5 or unorganized 37 points.
inline PointCloud RichCloud(bool organized, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-50.0f, 50.0f);
  const std::uint32_t w = organized ? 7 : 37, h = organized ? 5 : 1;
  PointCloud c = organized ? PointCloud::Organized(w, h) : PointCloud::Unorganized(w);
  const std::size_t n = c.size();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.intensity.resize(n);
  c.normals.resize(n);
  c.labels.resize(n);
  c.rgba.resize(n);
  c.ring.resize(n);
  c.time.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    c.points[i] = i % 6 == 3 ? Eigen::Vector3f(nan, nan, nan) : Eigen::Vector3f(u(rng), u(rng), u(rng) * 1e-3f);
    if (i == 1) c.points[i] = Eigen::Vector3f(1e-38f, -3.4028235e38f, 0.1f);  // extremes of float
    c.intensity[i] = u(rng);
    c.normals[i] = i % 5 == 2 ? Eigen::Vector3f(nan, nan, nan) : Eigen::Vector3f(Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized());
    c.labels[i] = static_cast<std::uint32_t>(rng());
    c.rgba[i] = static_cast<std::uint32_t>(rng());
    c.ring[i] = static_cast<std::uint16_t>(rng());
    c.time[i] = u(rng) * 1e-4f;
  }
  c.labels[0] = 0xFFFFFFFFu;
  // AddExtra may reallocate `extra`: add every field first, then take references.
  c.AddExtra("plane_id", FieldType::kUInt32);
  c.AddExtra("object_id", FieldType::kInt16);
  c.AddExtra("class", FieldType::kUInt8);
  c.AddExtra("offset", FieldType::kInt8, 2);
  c.AddExtra("wide", FieldType::kInt32);
  c.AddExtra("curvature", FieldType::kFloat32);
  c.AddExtra("hist", FieldType::kFloat64, 3);
  auto& plane = *c.FindExtra("plane_id");
  auto& object = *c.FindExtra("object_id");
  auto& cls = *c.FindExtra("class");
  auto& sgn = *c.FindExtra("offset");
  auto& wide = *c.FindExtra("wide");
  auto& curv = *c.FindExtra("curvature");
  auto& hist = *c.FindExtra("hist");
  for (std::size_t i = 0; i < n; ++i) {
    plane.values[i] = static_cast<double>(rng());
    object.values[i] = static_cast<double>(static_cast<int>(rng() % 65536) - 32768);
    cls.values[i] = static_cast<double>(rng() % 256);
    sgn.values[2 * i] = -128.0 + static_cast<double>(i % 256);
    sgn.values[2 * i + 1] = 127.0 - static_cast<double>(i % 17);
    wide.values[i] = i == 0 ? -2147483648.0 : static_cast<double>(static_cast<std::int32_t>(rng()));
    curv.values[i] = i % 4 == 0 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(u(rng));
    for (int k = 0; k < 3; ++k) hist.values[3 * i + k] = std::ldexp(static_cast<double>(rng()), -17 - k * 20);
  }
  c.sensor_pose = Pose3(Eigen::Quaterniond(0.5, -0.5, 0.5, 0.5), Eigen::Vector3d(1.25, -0.1, 1e-7));
  return c;
}

using facet::testing::ExpectFormatError;

}  // namespace facet::io::testing
