// The classification stage: per-point classes (vegetation, surface, linear; seed 002) from a
// model trained by `facet classify train`.
#include "facet/classify/classifier.hpp"
#include "facet/classify/label_map.hpp"
#include "facet/classify/model_io.hpp"
#include "facet/io/pcd.hpp"
#include "run_context.hpp"

namespace facet::pipeline::detail {

void RunClassificationStage(RunContext& ctx, StageReport& report) {
  const classify::ClassifierModel model = classify::LoadModel(ctx.config->classification.model);
  const classify::ClassificationResult r = classify::ClassifyCloud(ctx.cloud, model);
  ctx.classes = r.classes;
  PointCloud out;
  out.points = ctx.cloud.points;
  out.width = ctx.cloud.width;
  out.height = ctx.cloud.height;
  out.AddExtra("class", FieldType::kUInt32);
  out.AddExtra("confidence", FieldType::kFloat32);  // may move "class": look both up after
  ExtraField& cls = *out.FindExtra("class");
  ExtraField& conf = *out.FindExtra("confidence");
  for (std::size_t i = 0; i < out.size(); ++i) {
    cls.values[i] = r.classes[i];
    conf.values[i] = r.confidence[i];
  }
  WriteOutput(ctx, report, "classes.pcd", io::EncodePcd(out));
  nlohmann::json counts = nlohmann::json::object();
  for (std::uint32_t c = 0; c < 4; ++c) counts[c == 0 ? std::string("unclassified") : classify::ClassName(c)] = r.counts[c];
  report.summary = {{"model", ctx.config->classification.model}, {"classes", counts}};
}

}  // namespace facet::pipeline::detail
