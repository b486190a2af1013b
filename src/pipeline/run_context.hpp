#pragma once
// What the stages of one run hand each other (internal to the pipeline module).
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "facet/core/mesh.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"
#include "facet/evaluation/segcomp.hpp"
#include "facet/pipeline/plane_stage.hpp"
#include "facet/pipeline/polygon_stage.hpp"
#include "facet/io/pcd.hpp"
#include "facet/pipeline/run.hpp"
#include "facet/polygon/model.hpp"
#include "facet/polygon/outline.hpp"
#include "facet/semantic/knowledge.hpp"
#include "facet/semantic/scene.hpp"

namespace facet::pipeline::detail {

struct Trajectory {
  std::string name;    ///< "estimated", "ground truth"
  std::string colour;  ///< "#rrggbb"
  std::vector<Eigen::Vector3d> positions;
};

struct ReportImage {
  std::string title;
  std::string file;  ///< relative to the output folder
  std::string png;   ///< the bytes, embedded in report.html
};

/// One row of the registration table.
struct PairRegistration {
  std::size_t source = 0, target = 0;
  std::string status;
  double rmse_m = 0.0, overlap = 0.0;
  std::size_t iterations = 0;
  std::optional<double> translation_error_m;  ///< against poses.txt
  std::optional<double> rotation_error_deg;
};

struct RunContext {
  std::filesystem::path input;
  std::filesystem::path out;
  const RunConfig* config = nullptr;
  const RunProgress* progress = nullptr;

  bool sequence = false;
  std::vector<std::filesystem::path> frames;  ///< sequence: the frame files, sorted by name
  std::vector<PointCloud> frame_clouds;       ///< sequence: the frames as read
  bool camera_frames = false;                 ///< points in a camera frame (x right, y down, z forward)
  std::optional<CameraIntrinsics> camera;     ///< the input's pinhole camera, given or estimated (single frames)

  PointCloud cloud;  ///< the frame, or (sequence) the merged map in the first frame's coordinates
  std::optional<std::vector<std::uint32_t>> truth;  ///< per point of `cloud`, the ground-truth field
  std::optional<PlaneStageResult> planes;
  std::optional<evaluation::SegCompResult> segcomp;
  std::optional<PolygonStageResult> model;
  // Semantic labels (labels stage) and the refinement.
  std::optional<semantic::Knowledge> knowledge;
  std::optional<semantic::ObservedScene> scene;
  std::optional<semantic::LabellingResult> labelling;
  std::vector<std::size_t> plane_labels;  ///< label id per plane (knowledge->WildcardId() when unlabelled)
  std::optional<semantic::RefineResult> refinement;
  std::optional<std::vector<std::uint32_t>> classes;  ///< per point of `cloud` (classification stage)
  std::vector<PairRegistration> registrations;
  std::vector<Pose3> frame_poses;  ///< sequence: T_first_i of every frame
  std::vector<Trajectory> trajectories;
  std::vector<ReportImage> images;
};

// The stages; each throws (any std::exception) to fail, and fills `report` (outputs, summary).
void RunInputStage(RunContext& ctx, StageReport& report);
void RunRegistrationStage(RunContext& ctx, StageReport& report);
void RunMapStage(RunContext& ctx, StageReport& report);
void RunPlaneStage(RunContext& ctx, StageReport& report);
void RunEvaluationStage(RunContext& ctx, StageReport& report);
void RunPolygonStage(RunContext& ctx, StageReport& report);
void RunLabelStage(RunContext& ctx, StageReport& report);
void RunRefinementStage(RunContext& ctx, StageReport& report);
void RunClassificationStage(RunContext& ctx, StageReport& report);
void RunFieldStage(RunContext& ctx, StageReport& report);
void RunFilterStage(RunContext& ctx, StageReport& report);
/// report.html from the context and the stage reports so far.
void RunReportStage(RunContext& ctx, const std::vector<StageReport>& stages, StageReport& report);

/// "#rrggbb" of a semantic label: wall grey, floor brown, ceiling light grey, door blue, the
/// wildcard dark grey, other labels by id.
std::string SemanticLabelHex(const std::string& name, std::size_t id);

/// Writes `bytes` as ctx.out / file and records it in report.outputs.
void WriteOutput(const RunContext& ctx, StageReport& report, const std::string& file, const std::string& bytes);

}  // namespace facet::pipeline::detail
