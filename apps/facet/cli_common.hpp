#pragma once
// Shared conventions of every `facet` subcommand: exit codes, --json output, errors, progress.
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "facet/pipeline/plane_stage.hpp"
#include "facet/pipeline/run.hpp"
#include "facet/registration/icp.hpp"

namespace facet::cli {

/// Exit codes: 0 success, 1 runtime failure, 2 bad usage or bad input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;
inline constexpr int kExitBadInput = 2;

/// Thrown by subcommands for bad usage (wrong combination of flags, unknown value).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a subcommand returns: the JSON object printed under --json, and the human summary.
struct CommandOutput {
  nlohmann::json json = nlohmann::json::object();
  std::string summary;  ///< printed without --json; may be multi-line
};

/// Thrown by a subcommand whose work partly failed: `output` is printed as on success (the summary,
/// or the JSON under --json) and facet exits with kExitRuntime.
class PartialFailure : public std::runtime_error {
 public:
  explicit PartialFailure(CommandOutput out) : std::runtime_error("partly failed"), output(std::move(out)) {}
  CommandOutput output;
};

/// A subcommand: registers its options on `sub` and returns the action to run once parsed.
using Action = std::function<CommandOutput()>;

/// Registers every subcommand (one Register* per cmd_*.cpp file).
void RegisterInfo(CLI::App& app, Action& action);
void RegisterConvert(CLI::App& app, Action& action);
void RegisterSimulate(CLI::App& app, Action& action);
void RegisterPlanes(CLI::App& app, Action& action);
void RegisterEval(CLI::App& app, Action& action);
void RegisterModel(CLI::App& app, Action& action);
void RegisterMesh(CLI::App& app, Action& action);
void RegisterRegister(CLI::App& app, Action& action);
void RegisterRun(CLI::App& app, Action& action);
void RegisterDemo(CLI::App& app, Action& action);
void RegisterScanmatch(CLI::App& app, Action& action);
void RegisterMap3d(CLI::App& app, Action& action);
void RegisterEvalTrajectory(CLI::App* eval, Action& action);  // facet eval trajectory (cmd_eval_trajectory.cpp)

/// The stage table of a run, one line per stage, coloured when `colour`.
std::string RunSummary(const pipeline::RunResult& result, bool colour);
/// RunPipeline with progress bars on stderr (none when quiet or stderr is not a terminal).
pipeline::RunResult RunWithProgress(const std::filesystem::path& input, const pipeline::RunConfig& config,
                                    const std::filesystem::path& output_dir, bool quiet);
void RegisterLabel(CLI::App& app, Action& action);
void RegisterRefine(CLI::App& app, Action& action);
void RegisterClassify(CLI::App& app, Action& action);
void RegisterField(CLI::App& app, Action& action);
void RegisterTof(CLI::App& app, Action& action);
void RegisterOdometry(CLI::App& app, Action& action);

/// Throws UsageError unless `path` names an existing regular file (bad input: exit code 2).
inline void RequireInputFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw UsageError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw UsageError(path + ": is a directory, not a file");
}

/// `--noise` of planes and model: the plane stage's noise source, by its name in
/// pipeline::kNoiseSourceNames. UsageError (naming every valid value) otherwise.
inline pipeline::NoiseSource NoiseSourceOption(const std::string& command, const std::string& name) {
  if (const std::optional<pipeline::NoiseSource> source = pipeline::ParseNoiseSource(name)) return *source;
  std::string names;
  for (const auto& [source, n] : pipeline::kNoiseSourceNames) names += (names.empty() ? "" : ", ") + std::string(n);
  throw UsageError(command + ": --noise must be one of " + names + ", got '" + name + "'");
}

/// What `--method` names for `command` (register, odometry): ICP (icp = point to point,
/// point-to-plane, gicp = generalized ICP, plane to plane) or features (seed 004's amplitude-image features; the metric is then that of
/// the optional ICP refinement). UsageError otherwise.
struct RegistrationMethod {
  bool features = false;
  registration::IcpMetric metric = registration::IcpMetric::kPointToPlane;
};
inline RegistrationMethod RegistrationMethodOption(const std::string& command, const std::string& method) {
  if (method == "icp") return {false, registration::IcpMetric::kPointToPoint};
  if (method == "point-to-plane") return {false, registration::IcpMetric::kPointToPlane};
  if (method == "gicp") return {false, registration::IcpMetric::kPlaneToPlane};
  if (method == "features") return {true, registration::IcpMetric::kPointToPlane};
  throw UsageError(command + ": --method must be icp, point-to-plane, gicp or features, got '" + method + "'");
}

/// `--search` of register and odometry: how point-to-plane ICP finds its partners.
inline constexpr const char* kIcpSearchHelp =
    "point-to-plane partners: projective (default; an organized target: the nearest pixel around each point's "
    "projection through a pinhole fitted to the target, the plane of its pixel patch; a target that is not organized "
    "or not a pinhole image is aligned with kd-tree), kd-tree (nearest point, k-NN normals), voxel-planes (the "
    "target's cell planes, one hash probe per point, at most 5000 source points: much faster, smaller basin) or auto "
    "(voxel-planes, and kd-tree from the start again when that does not converge); docs/registration.md";
/// The `--search` name of the search that gave a result (IcpResult::target_search).
inline const char* IcpSearchName(registration::IcpTargetSearch search) {
  switch (search) {
    case registration::IcpTargetSearch::kVoxelPlanes: return "voxel-planes";
    case registration::IcpTargetSearch::kKdTree: return "kd-tree";
    case registration::IcpTargetSearch::kAuto: return "auto";
    case registration::IcpTargetSearch::kProjective: return "projective";
  }
  return "kd-tree";
}
/// Sets `config`'s target search from `--search` (kd-tree, voxel-planes, auto, projective; voxel-planes also
/// caps the matched source points at 5000, the setting of bench/registration; auto is IcpTargetSearch::kAuto,
/// whose planes take IcpConfig::auto_plane_points; projective is IcpTargetSearch::kProjective on every
/// source point). UsageError otherwise.
inline void ApplyIcpSearchOption(const std::string& command, const std::string& search,
                                 registration::IcpConfig& config) {
  if (search == "voxel-planes") {
    config.target_search = registration::IcpTargetSearch::kVoxelPlanes;
    config.max_match_points = 5000;
  } else if (search == "auto") {
    config.target_search = registration::IcpTargetSearch::kAuto;
  } else if (search == "kd-tree") {
    config.target_search = registration::IcpTargetSearch::kKdTree;
  } else if (search == "projective") {
    config.target_search = registration::IcpTargetSearch::kProjective;
  } else {
    throw UsageError(command + ": --search wants kd-tree, voxel-planes, auto or projective, got '" + search + "'");
  }
}

/// Milliseconds elapsed since `start`.
/// A default value for a help text, shortest form ("0.1", "0.001").
inline std::string Number(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

inline double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// A progress bar on stderr, drawn only when stderr is a terminal. Update(done, total).
class Progress {
 public:
  explicit Progress(std::string label);
  ~Progress();
  void Update(std::size_t done, std::size_t total);

 private:
  std::string label_;
  bool enabled_;
  int last_percent_ = -1;
};

}  // namespace facet::cli
