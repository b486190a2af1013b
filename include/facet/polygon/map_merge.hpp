#pragma once
/// \file Merging the polygons of several frames of a map (seed 001 §3.2, across frames): every
/// frame's polygons are moved into the world frame by the frame's pose; polygons of different
/// or the same frames whose planes agree (normals within max_angle_deg, facing the same way, and
/// each polygon's centroid within max_offset_m of the other's plane) and whose outlines overlap
/// or come within `cell_m` of each other are grouped, transitively (so merging repeats until no
/// pair qualifies). Each group's polygons are projected onto the group's plane (area-weighted
/// mean normal through the area-weighted mean centroid) and united on a raster of `cell_m`
/// (a cell is in when its centre is inside one of the polygons: the union's area without bias);
/// the union's boundary is traced (valid rings by construction, holes kept) and simplified by
/// Douglas–Peucker at `simplify_m`, validity preserved. Results may be non-convex; a group whose
/// polygons only touched bounding boxes can give several polygons.
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/pose.hpp"
#include "facet/polygon/outline.hpp"

namespace facet::polygon {

struct MapMergeConfig {
  double max_angle_deg = 5.0;         ///< [deg], (0, 90): max angle between two polygons' normals
  double max_offset_m = 0.05;         ///< [m], > 0: max distance of either centroid to the other's plane
  double cell_m = 0.01;               ///< [m], > 0: raster cell of the union (gap and overlap tolerance)
  double simplify_m = 0.02;           ///< [m], >= 0: Douglas–Peucker tolerance of the merged outlines
  double min_polygon_area_m2 = 1e-3;  ///< [m²], >= 0: smaller merged parts are dropped
  double min_hole_area_m2 = 1e-3;     ///< [m²], >= 0: smaller holes of the union are filled
  std::size_t max_grid_cells = 4'000'000;  ///< [cells], >= 16: the cell grows to keep a group's raster below
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const MapMergeConfig& config);

/// One frame's polygons (in the frame's coordinates) and its pose T_world_frame.
struct FramePolygons {
  Pose3 T_world_frame;
  std::vector<PlanarPolygon> polygons;
};

enum class MapMergeStatus : std::uint8_t {
  kOk,          ///< at least one merged polygon
  kNoPolygons,  ///< no input polygon
  kTooSmall,    ///< every merged part was below min_polygon_area_m2
};
/// "ok", "no_polygons", "too_small".
std::string ToString(MapMergeStatus status);

struct MapMergeResult {
  MapMergeStatus status = MapMergeStatus::kOk;
  /// World-frame polygons, valid; plane_id = 1 + the group index (groups ordered by their first
  /// input polygon), largest first within a group.
  std::vector<PlanarPolygon> polygons;
  std::size_t input_polygons = 0;
  std::size_t groups = 0;           ///< sets of coplanar, overlapping or adjacent polygons
  std::size_t merged_groups = 0;    ///< groups of more than one input polygon
  double cell_m = 0.0;              ///< [m] largest raster cell used (grown for huge groups)
};

/// Throws std::invalid_argument for a bad config; input polygons should be valid (as
/// ExtractOutlines gives them); non-finite ones are skipped.
MapMergeResult MergeMapPolygons(const std::vector<FramePolygons>& frames, const MapMergeConfig& config = {});

}  // namespace facet::polygon
