#pragma once
// Synthetic point sets with known geometry for the classify tests: a noisy plane, a sphere, a
// line (wire), a volumetric scatter (foliage), each deterministic for its seed.
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <random>

#include "facet/core/point_cloud.hpp"

namespace facet::classify::testing {

/// A `side` × `side` grid of spacing `step` in z = 0, with N(0, noise) on z; class 2 (surface).
inline void AddPlane(PointCloud& c, int side, double step, double noise, std::uint64_t seed,
                     const Eigen::Vector3f& offset = Eigen::Vector3f::Zero()) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      c.points.push_back(offset + Eigen::Vector3f(static_cast<float>(i * step), static_cast<float>(j * step),
                                                  static_cast<float>(noise > 0 ? n(rng) : 0.0)));
}

/// `count` points along x from `start`, spacing `step`, with N(0, noise) across; linear.
inline void AddLine(PointCloud& c, int count, double step, double noise, std::uint64_t seed,
                    const Eigen::Vector3f& start) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  for (int i = 0; i < count; ++i)
    c.points.push_back(start + Eigen::Vector3f(static_cast<float>(i * step), static_cast<float>(n(rng)),
                                               static_cast<float>(n(rng))));
}

/// `count` points uniform in a cube of edge `edge` at `corner`; vegetation-like scatter.
inline void AddScatter(PointCloud& c, int count, double edge, std::uint64_t seed,
                       const Eigen::Vector3f& corner) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, edge);
  for (int i = 0; i < count; ++i)
    c.points.push_back(corner + Eigen::Vector3f(static_cast<float>(u(rng)), static_cast<float>(u(rng)),
                                                static_cast<float>(u(rng))));
}

/// `count` points uniform on a sphere of `radius` around `center` (Fibonacci spiral).
inline void AddSphere(PointCloud& c, int count, double radius, const Eigen::Vector3f& center) {
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count;
    const double r = std::sqrt(1.0 - z * z);
    const double a = golden * i;
    c.points.push_back(center +
                       (radius * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z)).cast<float>());
  }
}

inline void Finish(PointCloud& c) {
  c.width = static_cast<std::uint32_t>(c.points.size());
  c.height = 1;
}

}  // namespace facet::classify::testing
