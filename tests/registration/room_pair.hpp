#pragma once
/// \file Test pairs of the ICP tests: two simulated SR-3000 frames of the room (known relative
/// pose) and a seeded perturbation of a pose (rotation about a random axis, shift along a random
/// direction).
#include <cstdint>
#include <random>

#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::registration {

struct PairFixture {
  PointCloud source, target;
  Pose3 truth;  ///< T_target_source
};

inline PairFixture RoomPair() {
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  const auto path = sensor::RoomPath(room, 12);
  const Pose3 T_world_target = sensor::CameraPose(path[3]), T_world_source = sensor::CameraPose(path[5]);
  PairFixture f;
  f.target = sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(), T_world_target, 11);
  f.source = sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(), T_world_source, 12);
  f.truth = T_world_target.Inverse() * T_world_source;
  return f;
}

inline Pose3 Perturbation(double angle_rad, double shift_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis)), shift_m * dir);
}

}  // namespace facet::registration
