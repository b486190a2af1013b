// Simulator ground truth of field frames: plant returns, the true steering, height agreement.
#include "facet/field/field_truth.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace facet::field {

bool HasSimulatorTruth(const PointCloud& frame) {
  const ExtraField* c = frame.FindExtra("class");
  return c != nullptr && c->count == 1 && c->values.size() == frame.size();
}

FrameTruth TruthOfFrame(const PointCloud& frame, const Pose3& T_world_sensor,
                        const FieldPipelineConfig& config) {
  FrameTruth truth;
  if (!HasSimulatorTruth(frame) || !voxel::IsUsablePose(T_world_sensor)) return truth;
  const ExtraField& cls = *frame.FindExtra("class");
  const Pose3 T_level_sensor = LevelFrame(T_world_sensor).Inverse() * T_world_sensor;
  const voxel::ObstacleConfig& ob = config.obstacle;
  std::size_t left = 0, right = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (!frame.IsValid(i) || cls.values[i] != 3.0) continue;
    const Eigen::Vector3d p = frame.points[i].cast<double>();
    truth.plant_points_world.push_back((T_world_sensor * p).cast<float>());
    const double r = p.norm();
    const filter::RangeGateConfig& gate = config.obstacle_filter.range_gate_config;
    if (r < gate.min_range_m || r > gate.max_range_m) continue;
    const Eigen::Vector3d q = T_level_sensor * p;
    if (q.x() < ob.ahead_min_m || q.x() > ob.ahead_max_m || std::abs(q.y()) > ob.half_width_m) continue;
    ++truth.plant_points_in_rectangle;
    ++(q.y() > 0 ? left : right);
  }
  truth.steering = voxel::SteerAway(left >= ob.min_points_inside, right >= ob.min_points_inside);
  return truth;
}

voxel::ColumnMaps TruthCanopy(const voxel::VoxelGrid& plant_grid, const FieldPipelineConfig& config) {
  return voxel::ColumnMapsOfPlants(
      ApplyMapMorphology(plant_grid.Occupied(config.min_points_per_voxel), config),
      plant_grid.voxel_size_m());
}

HeightComparison CompareHeights(const voxel::ColumnMaps& measured, const voxel::ColumnMaps& truth) {
  HeightComparison h;
  std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> top;
  for (std::uint32_t r = 0; r < measured.ny; ++r)
    for (std::uint32_t c = 0; c < measured.nx; ++c) {
      const std::int32_t z = measured.top_key_z[std::size_t{r} * measured.nx + c];
      if (z != voxel::kNoVoxel)
        top[{measured.x0 + static_cast<std::int32_t>(c), measured.y0 + static_cast<std::int32_t>(r)}] = z;
    }
  std::vector<double> errors;
  std::size_t truth_columns = 0, missed = 0;
  for (std::uint32_t r = 0; r < truth.ny; ++r)
    for (std::uint32_t c = 0; c < truth.nx; ++c) {
      const std::int32_t z = truth.top_key_z[std::size_t{r} * truth.nx + c];
      if (z == voxel::kNoVoxel) continue;
      ++truth_columns;
      const auto it =
          top.find({truth.x0 + static_cast<std::int32_t>(c), truth.y0 + static_cast<std::int32_t>(r)});
      if (it == top.end()) {
        ++missed;
        continue;
      }
      errors.push_back(std::abs(static_cast<double>(it->second - z)));
    }
  h.columns = errors.size();
  h.missed_fraction =
      truth_columns > 0 ? static_cast<double>(missed) / static_cast<double>(truth_columns) : 0.0;
  if (errors.empty()) return h;
  double sum = 0;
  for (double e : errors) sum += e;
  h.mean_abs_error_voxels = sum / static_cast<double>(errors.size());
  const auto at = static_cast<std::ptrdiff_t>(std::floor(0.9 * static_cast<double>(errors.size() - 1)));
  std::nth_element(errors.begin(), errors.begin() + at, errors.end());
  h.p90_abs_error_voxels = errors[static_cast<std::size_t>(at)];
  return h;
}

}  // namespace facet::field
