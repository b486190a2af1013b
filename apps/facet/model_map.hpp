#pragma once
// facet model DIR --merge: every frame of a folder modelled on its own (the polygon stage of
// `facet model`), its polygons moved into the world frame by poses.txt and merged across frames
// (polygon/map_merge.hpp).
#include <string>

#include "cli_common.hpp"
#include "facet/pipeline/polygon_stage.hpp"
#include "facet/polygon/map_merge.hpp"

namespace facet::cli {

struct MapModelOptions {
  std::string dir;            ///< frames (.pcd or .ply, in name order) and poses.txt (one T_world_sensor per frame)
  std::string output;         ///< the merged model mesh (.ply or .obj)
  std::string polygons_path;  ///< also the merged polygons as JSON (empty: not written)
  pipeline::PolygonStageConfig stage;
  polygon::MapMergeConfig merge;
};

/// UsageError for a folder without frames or poses.txt, or a pose count that differs from the
/// frame count.
CommandOutput RunMapModel(const MapModelOptions& o);

}  // namespace facet::cli
