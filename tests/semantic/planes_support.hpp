#pragma once
// Hand-made plane observations of rooms for the semantic tests.
#include <random>
#include <vector>

#include "facet/semantic/knowledge.hpp"
#include "facet/semantic/labelling.hpp"
#include "facet/semantic/relations.hpp"

namespace facet::semantic::testing {

inline PlaneObservation Obs(const Eigen::Vector3d& normal, const Eigen::Vector3d& centroid, std::size_t points,
                            double up_m, double side_m) {
  PlaneObservation o;
  o.plane = Plane::FromPointNormal(centroid, normal);
  o.centroid = centroid;
  o.points = points;
  o.extent = PlaneExtent{up_m, side_m};
  return o;
}

/// A 6 × 4 × 2.6 m room: floor, ceiling, four walls (ids 0..5).
inline std::vector<PlaneObservation> BoxRoom() {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  return {Obs(Z, {3, 2, 0}, 20000, 0, 6), Obs(-Z, {3, 2, 2.6}, 15000, 0, 6), Obs(X, {0, 2, 1.3}, 8000, 2.6, 4),
          Obs(-X, {6, 2, 1.3}, 7000, 2.6, 4), Obs(Y, {3, 0, 1.3}, 9000, 2.6, 6), Obs(-Y, {3, 4, 1.3}, 9500, 2.6, 6)};
}

inline std::size_t Id(const Knowledge& k, const char* name) { return static_cast<std::size_t>(k.LabelId(name)); }

inline std::vector<std::string> Names(const Knowledge& k, const Labelling& l) {
  std::vector<std::string> out;
  for (const std::size_t id : l.labels) out.push_back(k.LabelName(id));
  return out;
}

/// n random planes: random orientations snapped to the axes with probability 0.8 (plus a small
/// tilt), random centroids in a 6 × 4 × 2.6 m box, random extents and point counts.
inline std::vector<PlaneObservation> RandomPlanes(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<PlaneObservation> out;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d normal;
    if (u(rng) < 0.8) {
      const int axis = static_cast<int>(u(rng) * 3) % 3;
      normal = Eigen::Vector3d::Unit(axis) + 0.05 * Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    } else {
      normal = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    }
    const double heights[] = {0.0, 2.6, 1.3, 1.0, 0.7};
    const Eigen::Vector3d c(6 * u(rng), 4 * u(rng), heights[static_cast<int>(u(rng) * 5) % 5]);
    const double up = 0.4 + 2.4 * u(rng), side = 0.3 + 5 * u(rng);
    out.push_back(Obs(normal.normalized(), c, 100 + static_cast<std::size_t>(u(rng) * 10000), up, side));
  }
  return out;
}

}  // namespace facet::semantic::testing
