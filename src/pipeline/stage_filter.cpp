// The filter stage: the range-image filters of the filter module on a single frame, in place.
#include "facet/filter/filter_stage.hpp"
#include "facet/io/pcd.hpp"
#include "run_context.hpp"

namespace facet::pipeline::detail {

void RunFilterStage(RunContext& ctx, StageReport& report) {
  const filter::FilterStageResult r = filter::RunFilterStage(ctx.cloud, ctx.config->filter.filters);
  WriteOutput(ctx, report, "filtered.pcd", io::EncodePcd(ctx.cloud));
  report.summary = {{"status", filter::ToString(r.status)},
                    {"input_valid", r.input_valid},
                    {"output_valid", r.output_valid},
                    {"removed",
                     {{"amplitude", r.removed_amplitude},
                      {"depth_edges", r.removed_depth_edges},
                      {"median", r.removed_median},
                      {"range_gate", r.removed_range_gate}}}};
  if (r.status != filter::FilterStatus::kOk)
    report.message = std::string("a filter step was skipped (") + filter::ToString(r.status) + ")";
}

}  // namespace facet::pipeline::detail
