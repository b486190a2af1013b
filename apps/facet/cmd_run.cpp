// facet run IN|DIR: the whole pipeline (planes, evaluation, polygons; registration and map for a
// folder of frames) into one output folder with report.html.
#include <unistd.h>

#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "facet/pipeline/run.hpp"

namespace facet::cli {
namespace {

struct RunOptions {
  std::string input, config_path, output_dir;
  bool quiet = false, print_config = false, json = false;
};

}  // namespace

std::string RunSummary(const pipeline::RunResult& result, bool colour) {
  const auto paint = [colour](const std::string& text, const char* code) {
    return colour ? std::string("\033[") + code + "m" + text + "\033[0m" : text;
  };
  std::ostringstream s;
  for (const pipeline::StageReport& st : result.stages) {
    const std::string status = pipeline::ToString(st.status);
    const char* code = st.status == pipeline::StageStatus::kOk ? "32" : st.status == pipeline::StageStatus::kFailed ? "31" : "33";
    char time[32];
    std::snprintf(time, sizeof(time), "%9.1f ms", st.time_ms);
    s << "  " << paint(status, code) << std::string(8 - status.size(), ' ') << st.name
      << std::string(st.name.size() < 13 ? 13 - st.name.size() : 1, ' ') << time;
    if (!st.message.empty()) s << "  " << st.message;
    s << "\n";
  }
  const pipeline::StageReport* report = result.Find("report");
  s << (result.ok() ? paint("ok", "32") : paint("a stage failed", "31")) << ": outputs in " << result.output_dir.string();
  if (report != nullptr && report->status == pipeline::StageStatus::kOk)
    s << "\n  report: " << (result.output_dir / "report.html").string();
  return s.str();
}

pipeline::RunResult RunWithProgress(const std::filesystem::path& input, const pipeline::RunConfig& config,
                                    const std::filesystem::path& output_dir, bool quiet) {
  std::unique_ptr<Progress> bar;
  std::string current;
  pipeline::RunProgress progress;
  if (!quiet)
    progress = [&](const std::string& stage, std::size_t done, std::size_t total) {
      if (stage != current) {
        bar.reset();  // ends the previous bar's line
        current = stage;
        bar = std::make_unique<Progress>("run: " + stage);
      }
      bar->Update(done, total);
    };
  pipeline::RunResult result = pipeline::RunPipeline(input, config, output_dir, progress);
  bar.reset();
  return result;
}

namespace {

CommandOutput Run(const RunOptions& o) {
  CommandOutput out;
  if (o.print_config) {
    out.json = pipeline::DefaultRunConfigJson();
    out.summary = out.json.dump(2);
    return out;
  }
  if (o.input.empty()) throw UsageError("run: IN (a point file or a folder of frames) is required");
  if (o.output_dir.empty()) throw UsageError("run: -o OUTDIR is required");
  if (!std::filesystem::exists(o.input)) throw UsageError(o.input + ": no such file or folder");
  const pipeline::RunConfig config = o.config_path.empty() ? pipeline::RunConfig{} : pipeline::ReadRunConfig(o.config_path);
  const pipeline::RunResult result = RunWithProgress(o.input, config, o.output_dir, o.quiet || o.json);
  out.json = result.ToJson();
  out.summary = o.quiet ? std::string() : RunSummary(result, ::isatty(STDOUT_FILENO) == 1);
  // The outputs of the stages that ran are kept; the exit code says that one failed.
  if (!result.ok()) throw PartialFailure(std::move(out));
  return out;
}

}  // namespace

void RegisterRun(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand(
      "run", "the whole pipeline on a frame or a folder of frames: planes, evaluation, polygons (registration and "
             "map for folders), with report.html");
  auto o = std::make_shared<RunOptions>();
  sub->add_option("IN", o->input, "a point file, or a folder of frames (a sequence; poses.txt is the ground truth)");
  sub->add_option("-o,--output", o->output_dir, "output folder (created; the stages' files, run.json, report.html)");
  sub->add_option("--config", o->config_path,
                  "JSON configuration; keys not given keep their defaults (see --print-config)");
  sub->add_flag("--print-config", o->print_config, "print the default configuration (every key) and exit");
  sub->add_flag("--quiet", o->quiet, "no progress bars and no summary");
  sub->add_flag("--json", o->json, "print one JSON object (run.json)");
  sub->callback([&action, o] { action = [o]() { return Run(*o); }; });
}

}  // namespace facet::cli
