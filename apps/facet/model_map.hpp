#pragma once
// facet model DIR --merge: every frame of a folder modelled on its own (the polygon stage of
// `facet model`), its polygons moved into the world frame by poses.txt and merged across frames
// (polygon/map_merge.hpp).
#include <string>

#include "cli_common.hpp"
#include "facet/pipeline/plane_stage.hpp"
#include "facet/pipeline/polygon_stage.hpp"
#include "facet/polygon/map_merge.hpp"

namespace facet::cli {

struct MapModelOptions {
  std::string dir;            ///< frames (.pcd or .ply, in name order) and poses.txt (one T_world_sensor per frame)
  std::string output;         ///< the merged model mesh (.ply or .obj)
  std::string polygons_path;  ///< also the merged polygons as JSON (empty: not written)
  pipeline::PolygonStageConfig stage;
  polygon::MapMergeConfig merge;
  pipeline::NoiseSource noise = pipeline::NoiseSource::kNone;  ///< as `facet model --noise`
};

/// The segmentation of `facet model` (region growing with the paper's thresholds, or noise-aware
/// ones whose σ(r) comes from `noise`, as `facet planes --noise`); with a σ(r), `stage`'s outlines
/// take it for their simplification tolerance (else they keep OutlineConfig's default model).
SegmentationResult SegmentForModel(const PointCloud& cloud, pipeline::NoiseSource noise,
                                   pipeline::PolygonStageConfig& stage);

/// UsageError for a folder without frames or poses.txt, or a pose count that differs from the
/// frame count.
CommandOutput RunMapModel(const MapModelOptions& o);

}  // namespace facet::cli
