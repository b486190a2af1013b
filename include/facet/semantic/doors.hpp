#pragma once
/// \file Doors that are only a gap in a wall (an open door with nothing behind it, seed 003's
/// "door" without a leaf to label): door-sized notches at the floor in a wall's outline.
///
/// Per wall plane, its points in the wall's (side, height) frame (height along `up` projected
/// into the wall) are covered by the concave outline of the polygon module (OutlinePointSet:
/// scan-line gaps bridged, holes and notches kept) rasterized at `cell_m`. Each column's lowest
/// covered cell is measured from the floor (the labelled floor plane with the most points, met
/// straight below the wall's centroid). A door is a run of adjacent columns whose lowest covered
/// cell starts at least `floor_tolerance_m` above the floor, with columns on both sides that do
/// reach the floor (within `floor_tolerance_m`: a notch, not the wall's end), width (run length ×
/// cell) in [min_width_m, max_width_m] and height (median of the run's lowest covered heights)
/// in [min_height_m, max_height_m]: there is wall above the gap (a lintel). Windows (holes that
/// do not reach the floor) and occlusion shadows of low clutter fail the height test.
#include <Eigen/Core>
#include <vector>

#include "facet/semantic/refine.hpp"

namespace facet::semantic {

struct DoorConfig {
  double min_width_m = 0.6;          ///< [m], > 0
  double max_width_m = 1.4;          ///< [m], >= min_width_m
  double min_height_m = 1.8;         ///< [m], > 0: gap height above the floor
  double max_height_m = 2.3;         ///< [m], >= min_height_m
  double floor_tolerance_m = 0.15;   ///< [m], > 0: "reaches the floor" (gap bottom, wall beside it)
  double cell_m = 0.05;              ///< [m], > 0: raster of the wall outline
  double max_distance_m = 0.1;       ///< [m], > 0: wall points farther from the plane are ignored
  std::size_t max_cells = 4'000'000; ///< [cells], >= 1: a wall needing more is skipped
};
/// Throws std::invalid_argument naming the field.
void Validate(const DoorConfig& config);

struct Door {
  std::size_t wall = 0;                              ///< index of the wall plane in the input
  double width_m = 0.0, height_m = 0.0;              ///< [m]
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< [m] centre of the opening, on the wall plane
};

/// `points[k]` are the points of `planes[k]`; walls and floors are the planes labelled
/// `wall_label` / `floor_label`. No floor: no doors. std::invalid_argument when sizes differ, the
/// config is out of range or `up` is not a unit vector.
std::vector<Door> FindDoorGaps(const std::vector<ModelPlane>& planes,
                               const std::vector<std::vector<Eigen::Vector3d>>& points, std::size_t wall_label,
                               std::size_t floor_label, const Eigen::Vector3d& up, const DoorConfig& config = {});

}  // namespace facet::semantic
