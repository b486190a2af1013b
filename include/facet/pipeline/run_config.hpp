#pragma once
/// \file The one configuration of `facet run`: every stage's Config struct, read from a JSON file
/// whose defaults are those structs' defaults (never restated). `DefaultRunConfigJson()` is the
/// complete file with every key at its default; a file may give any subset of it.
#include <cstddef>
#include <filesystem>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "facet/field/field_pipeline.hpp"
#include "facet/filter/filter_stage.hpp"
#include "facet/pipeline/plane_stage.hpp"
#include "facet/pipeline/polygon_stage.hpp"
#include "facet/registration/icp.hpp"
#include "facet/semantic/labelling.hpp"
#include "facet/semantic/refine.hpp"

namespace facet::pipeline {

/// Range-image filters on a single frame before the planes (amplitude thresholds, depth-edge /
/// mixed-pixel removal, median; see filter::FilterStageConfig). Off by default: it changes the
/// points every later stage sees; turn it on for ToF frames with flying pixels. Steps that cannot
/// run on the input (no amplitude, not organized) are skipped and reported.
struct FilterRunStageConfig {
  bool enabled = false;
  filter::FilterStageConfig filters;
};

/// Semantic labels of the planes (seed 003 §3) and the constrained refinement (§4).
struct LabelStageConfig {
  bool enabled = true;
  /// A knowledge file (Prolog-like facts, see docs/semantic.md); empty: the default net
  /// (config/knowledge/indoor.pl, compiled in).
  std::string knowledge;
  /// "auto": −y for camera frames (x right, y down), +z otherwise; or "X,Y,Z".
  std::string up = "auto";
  semantic::RelationConfig relations;  ///< its `up` is replaced by the one above
  semantic::LabellingConfig labelling;
  bool refine = true;                  ///< the refinement stage
  semantic::RefineConfig refinement;   ///< its relations and wildcard come from the above
};

/// Per-point terrain classes (seed 002) with a model from `facet classify train`; off by default
/// (it needs a model trained on data like the input's).
struct ClassificationStageConfig {
  bool enabled = false;
  std::string model;  ///< the model file; required when enabled
};

/// The field-robot pipeline of seed 004 on a sequence (a folder of decoded ToF frames with the
/// poses.txt of a z-up world, as `facet simulate --scene field-rows` writes): maps, canopy volume
/// and a steering decision per frame, as `facet field`. Off by default.
struct FieldStageConfig {
  bool enabled = false;
  field::FieldPipelineConfig pipeline;  ///< its grid.voxel_size_m is the config's "voxel_m"
};

struct EvaluationStageConfig {
  /// The per-point ground-truth field (simulator frames carry "plane_id"); the stage runs when
  /// the input has it.
  std::string truth_field = "plane_id";
  double tolerance = 0.8;  ///< T of Hoover et al. [-], (0.5, 1]
};

/// Sequences (a folder of frames): frame-to-frame ICP, chained.
struct SequenceStageConfig {
  registration::IcpConfig icp;  ///< point to plane with an adaptive limit by default
  double map_voxel_m = 0.02;    ///< [m], > 0: the merged map keeps one point per voxel
  std::size_t max_frames = 500; ///< [frames], >= 2: a longer folder is an error (bounded work)
};

struct ReportStageConfig {
  bool enabled = true;                     ///< write report.html
  std::size_t max_viewer_points = 150000;  ///< [points], >= 1000: the viewer shows a subsample above this
};

struct RunConfig {
  FilterRunStageConfig filter;
  PlaneStageConfig planes;
  PolygonStageConfig polygons;
  LabelStageConfig labels;
  ClassificationStageConfig classification;
  FieldStageConfig field;
  EvaluationStageConfig evaluation;
  SequenceStageConfig sequence;
  ReportStageConfig report;
};

/// The configuration as JSON: every key, at the values of `config`.
nlohmann::json RunConfigToJson(const RunConfig& config);
/// The defaults, as JSON (RunConfigToJson(RunConfig{})).
nlohmann::json DefaultRunConfigJson();
/// Reads a configuration: keys not given keep their defaults. Throws facet::FormatError naming
/// `source` and the key path ("planes.thresholds.gamma_m") for an unknown key, a value of the
/// wrong type, or an unknown enum name; std::invalid_argument when a value is out of range.
RunConfig RunConfigFromJson(const nlohmann::json& json, const std::string& source);
/// RunConfigFromJson of a file (JSON; its parse errors name the file and byte).
RunConfig ReadRunConfig(const std::filesystem::path& path);
/// Throws std::invalid_argument naming the field when a value is out of range.
void Validate(const RunConfig& config);
/// "X,Y,Z" → the unit vector; nullopt for anything else (or a zero vector).
std::optional<Eigen::Vector3d> ParseUpAxis(const std::string& text);

}  // namespace facet::pipeline
