// facet eval trajectory: absolute and relative trajectory errors against a reference.
#include <sstream>

#include "cli_common.hpp"
#include "facet/io/carmen.hpp"
#include "facet/io/trajectory.hpp"
#include "facet/evaluation/trajectory_error.hpp"

namespace facet::cli {
namespace {

bool IsCarmen(const std::string& path) {
  const std::string p = std::filesystem::path(path).filename().string();
  const auto ends = [&p](const std::string& s) { return p.size() >= s.size() && p.compare(p.size() - s.size(), s.size(), s) == 0; };
  return ends(".log") || ends(".log.gz") || ends(".clf") || ends(".clf.gz");
}

}  // namespace

void RegisterEvalTrajectory(CLI::App* eval, Action& action) {
  CLI::App* sub = eval->add_subcommand("trajectory", "ATE after alignment and relative errors over 1 m / 10 m");
  struct Args {
    std::string est, ref;
    double max_dt = evaluation::TrajectoryErrorConfig{}.max_time_difference_s;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--est", a->est, "estimated poses, TUM")->required();
  sub->add_option("--ref", a->ref, "reference: TUM, or a corrected CARMEN log (.log, .log.gz, .clf)")->required();
  sub->add_option("--max-dt", a->max_dt, "association tolerance [s] (default " + Number(a->max_dt) + ")");
  auto json_flag = std::make_shared<bool>(false);
  sub->add_flag("--json", *json_flag, "print one JSON object");
  sub->callback([&action, a, json_flag] {
    action = [a]() -> CommandOutput {
      RequireInputFile(a->est);
      RequireInputFile(a->ref);
      const auto est = io::ReadTumTrajectory(a->est);
      const auto ref = IsCarmen(a->ref) ? io::ReferenceFromCarmen(io::ReadCarmenLog(a->ref))
                                        : io::ReadTumTrajectory(a->ref);
      evaluation::TrajectoryErrorConfig config;
      config.max_time_difference_s = a->max_dt;
      const auto r = evaluation::EvaluateTrajectory(est, ref, config);
      if (r.status != evaluation::TrajectoryErrorStatus::kOk)
        throw UsageError("eval trajectory: only " + std::to_string(r.matched) + " of " + std::to_string(est.size()) +
                         " estimated poses match a reference pose in time");
      CommandOutput out;
      nlohmann::json segments = nlohmann::json::array();
      std::ostringstream s;
      s << "trajectory: " << r.matched << " poses matched" << (r.by_index ? " by index" : " by time")
        << ", reference " << r.reference_length_m << " m\n  ATE rmse " << r.ate_rmse_m << " m (mean " << r.ate_mean_m
        << ", max " << r.ate_max_m << ")";
      for (const auto& g : r.segments) {
        segments.push_back({{"length_m", g.length_m}, {"pairs", g.pairs}, {"translation_mean_m", g.translation_mean_m},
                            {"translation_rmse_m", g.translation_rmse_m}, {"rotation_mean_deg", g.rotation_mean_deg},
                            {"rotation_rmse_deg", g.rotation_rmse_deg}});
        s << "\n  " << g.length_m << " m segments (" << g.pairs << "): translation " << g.translation_mean_m
          << " m mean, rotation " << g.rotation_mean_deg << " deg mean";
      }
      out.json = {{"matched", r.matched},       {"by_index", r.by_index},    {"reference_length_m", r.reference_length_m},
                  {"ate_rmse_m", r.ate_rmse_m}, {"ate_mean_m", r.ate_mean_m}, {"ate_max_m", r.ate_max_m},
                  {"segments", segments}};
      out.summary = s.str();
      return out;
    };
  });
}

}  // namespace facet::cli
