#pragma once
/// \file `facet run`: one pipeline over a single frame (a point file) or a sequence (a folder of
/// frames), configured by one RunConfig. Every stage writes its outputs and `<stage>.summary.json` (its
/// summary) into the output folder; a failed stage says which and why, leaves the earlier outputs
/// intact, and the stages that needed it are skipped. report.html shows whatever ran.
///
/// Single frame: input → planes → evaluation (when the input carries the ground-truth field) →
/// polygons → report. Sequence: input → registration (frame-to-frame ICP, chained; compared with
/// poses.txt when the folder has one) → map (frames merged in the first frame's coordinates, one
/// point per voxel) → planes → evaluation → polygons → labels → refinement → report; optional:
/// classification (a trained model), field (seed 004's field-robot pipeline, sequences).
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "facet/pipeline/run_config.hpp"

namespace facet::pipeline {

enum class StageStatus : std::uint8_t { kOk, kFailed, kSkipped };
/// "ok", "failed", "skipped".
std::string ToString(StageStatus status);

struct StageReport {
  std::string name;                  ///< "input", "registration", "map", "planes", "evaluation", "polygons", "report"
  StageStatus status = StageStatus::kOk;
  std::string message;               ///< why it failed or was skipped; empty when ok
  double time_ms = 0.0;              ///< wall time of the stage (its computation and its files)
  std::vector<std::string> outputs;  ///< files written, relative to the output folder
  nlohmann::json summary = nlohmann::json::object();  ///< the numbers, also in <name>.summary.json
};

struct RunResult {
  std::vector<StageReport> stages;
  std::filesystem::path output_dir;
  bool ok() const;                        ///< no stage failed
  const StageReport* Find(const std::string& name) const;
  nlohmann::json ToJson() const;          ///< {"ok","output_dir","stages":[{name,status,message,time_ms,outputs,summary}]}
};

/// Called as each stage starts (done = index of the stage, total = stages planned) and, for long
/// stages, with progress inside the stage (frames registered, ...). May be empty.
using RunProgress = std::function<void(const std::string& stage, std::size_t done, std::size_t total)>;

/// Runs the pipeline on `input` (a point file facet reads, or a folder of them) into
/// `output_dir` (created if needed). Stage failures are reported in the result, not thrown;
/// throws only for an unusable input path or output folder (facet::IoError) or an invalid config
/// (std::invalid_argument). Writes run.json (RunResult::ToJson) last.
RunResult RunPipeline(const std::filesystem::path& input, const RunConfig& config,
                      const std::filesystem::path& output_dir, const RunProgress& progress = {});

}  // namespace facet::pipeline
