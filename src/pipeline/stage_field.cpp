// The field stage: seed 004's field-robot pipeline over the sequence's frames (facet field).
#include "facet/core/error.hpp"
#include "facet/field/field_sequence.hpp"
#include "facet/field/map_output.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/cloud_io.hpp"
#include "facet/io/trajectory.hpp"
#include "run_context.hpp"

namespace facet::pipeline::detail {

void RunFieldStage(RunContext& ctx, StageReport& report) {
  const std::filesystem::path poses_file = ctx.input / "poses.txt";
  if (!std::filesystem::exists(poses_file))
    throw IoError(poses_file.string() + ": the field stage needs the frames' poses in a z-up world");
  std::vector<Pose3> poses;
  for (const io::StampedPose& p : io::ReadTumTrajectory(poses_file)) poses.push_back(p.pose);
  if (poses.size() != ctx.frames.size())
    throw FormatError::InFile(poses_file.string(), std::to_string(poses.size()) + " poses for " +
                                                       std::to_string(ctx.frames.size()) + " frames");
  const field::FieldPipelineConfig& config = ctx.config->field.pipeline;
  const field::FieldSequenceResult r = field::RunFieldSequence(
      [&ctx](std::size_t i) { return ctx.frame_clouds[i]; }, poses, config,
      [&ctx](std::size_t done, std::size_t total) {
        if (*ctx.progress) (*ctx.progress)("field", done, total);
      });
  const std::filesystem::path dir = ctx.out / "field";
  std::filesystem::create_directories(dir);
  for (const std::filesystem::path& f : field::WriteColumnMaps(dir, r.maps.columns)) {
    report.outputs.push_back("field/" + f.filename().string());
    if (f.extension() == ".png")
      ctx.images.push_back({"field: " + f.stem().string() + " per column (seen from above)", report.outputs.back(),
                            io::ReadWholeFile(f)});
  }
  WriteOutput(ctx, report, "field/decisions.csv", r.decisions_csv);
  report.summary = field::FieldSequenceJson(r, config);
}

}  // namespace facet::pipeline::detail
