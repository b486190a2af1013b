#include "facet/pipeline/run.hpp"

#include <chrono>
#include <functional>
#include <new>
#include <set>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "run_context.hpp"

namespace facet::pipeline {
namespace {

using detail::RunContext;

struct PlannedStage {
  std::string name;
  std::vector<std::string> needs;  ///< stages that must have succeeded
  std::function<void(RunContext&, StageReport&)> run;
};

nlohmann::json StageJson(const StageReport& s) {
  return {{"name", s.name},     {"status", ToString(s.status)}, {"message", s.message},
          {"time_ms", s.time_ms}, {"outputs", s.outputs},        {"summary", s.summary}};
}

void WriteStageSummary(const std::filesystem::path& out, StageReport& s) {
  const std::string file = s.name + ".summary.json";
  s.outputs.push_back(file);
  io::WriteFileAtomically(out / file, StageJson(s).dump(2) + "\n");
}

}  // namespace

std::string ToString(StageStatus status) {
  switch (status) {
    case StageStatus::kOk: return "ok";
    case StageStatus::kFailed: return "failed";
    case StageStatus::kSkipped: return "skipped";
  }
  return "unknown";
}

bool RunResult::ok() const {
  for (const StageReport& s : stages)
    if (s.status == StageStatus::kFailed) return false;
  return true;
}

const StageReport* RunResult::Find(const std::string& name) const {
  for (const StageReport& s : stages)
    if (s.name == name) return &s;
  return nullptr;
}

nlohmann::json RunResult::ToJson() const {
  nlohmann::json stage_list = nlohmann::json::array();
  for (const StageReport& s : stages) stage_list.push_back(StageJson(s));
  return {{"ok", ok()}, {"output_dir", output_dir.string()}, {"stages", stage_list}};
}

RunResult RunPipeline(const std::filesystem::path& input, const RunConfig& config,
                      const std::filesystem::path& output_dir, const RunProgress& progress) {
  Validate(config);
  std::error_code ec;
  if (!std::filesystem::exists(input, ec)) throw IoError(input.string() + ": no such file or folder");
  std::filesystem::create_directories(output_dir, ec);
  if (ec || !std::filesystem::is_directory(output_dir))
    throw IoError(output_dir.string() + ": cannot create the output folder (" + ec.message() + ")");

  RunContext ctx;
  ctx.input = input;
  ctx.out = output_dir;
  ctx.config = &config;
  ctx.progress = &progress;
  ctx.sequence = std::filesystem::is_directory(input);

  std::vector<PlannedStage> plan;
  plan.push_back({"input", {}, detail::RunInputStage});
  if (ctx.sequence) {
    if (config.field.enabled) plan.push_back({"field", {"input"}, detail::RunFieldStage});
    plan.push_back({"registration", {"input"}, detail::RunRegistrationStage});
    plan.push_back({"map", {"registration"}, detail::RunMapStage});
    plan.push_back({"planes", {"map"}, detail::RunPlaneStage});
  } else if (config.filter.enabled) {
    plan.push_back({"filter", {"input"}, detail::RunFilterStage});
    plan.push_back({"planes", {"filter"}, detail::RunPlaneStage});
  } else {
    plan.push_back({"planes", {"input"}, detail::RunPlaneStage});
  }
  if (config.classification.enabled)
    plan.push_back({"classification", {ctx.sequence ? "map" : "input"}, detail::RunClassificationStage});
  plan.push_back({"evaluation", {"planes"}, detail::RunEvaluationStage});
  if (config.polygons.enabled) plan.push_back({"polygons", {"planes"}, detail::RunPolygonStage});
  if (config.labels.enabled) {
    plan.push_back({"labels", {"planes"}, detail::RunLabelStage});
    if (config.labels.refine) plan.push_back({"refinement", {"labels"}, detail::RunRefinementStage});
  }

  RunResult result;
  result.output_dir = output_dir;
  std::set<std::string> succeeded;
  const std::size_t total = plan.size() + (config.report.enabled ? 1 : 0);
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const PlannedStage& stage = plan[k];
    if (progress) progress(stage.name, k, total);
    StageReport report;
    report.name = stage.name;
    for (const std::string& need : stage.needs)
      if (!succeeded.contains(need) && report.status == StageStatus::kOk) {
        report.status = StageStatus::kSkipped;
        report.message = "needs the " + need + " stage, which did not succeed";
      }
    if (report.status == StageStatus::kOk) {
      const auto start = std::chrono::steady_clock::now();
      try {
        stage.run(ctx, report);
      } catch (const std::bad_alloc&) {
        report.status = StageStatus::kFailed;
        report.message = "out of memory";
      } catch (const std::exception& e) {
        report.status = StageStatus::kFailed;
        report.message = e.what();
      }
      report.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      // A stage may decline (no ground truth to evaluate against): it sets kSkipped itself.
      if (report.status == StageStatus::kOk) succeeded.insert(stage.name);
    }
    WriteStageSummary(output_dir, report);
    result.stages.push_back(std::move(report));
  }
  if (config.report.enabled) {
    if (progress) progress("report", plan.size(), total);
    StageReport report;
    report.name = "report";
    const auto start = std::chrono::steady_clock::now();
    try {
      detail::RunReportStage(ctx, result.stages, report);
    } catch (const std::exception& e) {
      report.status = StageStatus::kFailed;
      report.message = e.what();
    }
    report.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    WriteStageSummary(output_dir, report);
    result.stages.push_back(std::move(report));
  }
  if (progress) progress("done", total, total);
  io::WriteFileAtomically(output_dir / "run.json", result.ToJson().dump(2) + "\n");
  return result;
}

}  // namespace facet::pipeline
