// The scan matching benchmark (issue 4 speed): time per scan match on the likelihood-field
// pyramid (the mapping's match: Levenberg–Marquardt with the motion prior) for 181- and 361-beam
// simulated room scans, against a plain point-to-point ICP (registration module, no kernel, no
// voxel, fixed 0.5 m limit) on the same scan pairs and starts, rounds interleaved in one process;
// then the whole Intel log (incremental mapping + loop closure on noisy odometry) against its
// real duration. Times are this thread's CPU time. Field building is timed apart (it is done once per key scan, not per match).
// Run pinned to one core:
//
//   taskset -c 0 facet_bench_scanmatch [--out DIR] [--rounds N]
#include <algorithm>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <vector>

#include "../report.hpp"
#include "facet/io/carmen.hpp"
#include "facet/registration/icp.hpp"
#include "facet/scanmatch/estimate.hpp"
#include "facet/scanmatch/log_scans.hpp"
#include "facet/sensor/odometry.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::bench {
namespace {

/// This thread's CPU time [ms]: the machine is shared, so wall time would count other builds.
double CpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Pair {
  scanmatch::ScanPoints reference, query;
  Pose2 T_ref, T_query;
};

/// Consecutive-ish pairs (4 frames apart, about 0.4 m) of the simulated room scans.
std::vector<Pair> RoomPairs(unsigned beams) {
  const sensor::RoomConfig c;
  const sensor::RayCaster caster(sensor::MakeRoom(c));
  const auto path = sensor::RoomPath(c, 40);
  sensor::Laser2DConfig laser;
  laser.beams = beams;
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i + 4 < path.size(); i += 4) {
    const auto a = sensor::SimulateLaser2D(caster, laser, path[i], 10 + i);
    const auto b = sensor::SimulateLaser2D(caster, laser, path[i + 4], 20 + i);
    pairs.push_back({scanmatch::ToScanPoints(a.scan), scanmatch::ToScanPoints(b.scan), a.scan.robot_pose,
                     b.scan.robot_pose});
  }
  return pairs;
}

PointCloud Cloud(const std::vector<Eigen::Vector2d>& pts, const Pose2& T) {
  PointCloud c = PointCloud::Unorganized(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d p = T * pts[i];
    c.points[i] = Eigen::Vector3f(float(p.x()), float(p.y()), 0.0f);
  }
  return c;
}

double PositionError(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace
}  // namespace facet::bench

int main(int argc, char** argv) {
  using namespace facet;
  using namespace facet::bench;
  CLI::App app("scan matching benchmark");
  CommonOptions common;
  AddCommonOptions(app, common);
  CLI11_PARSE(app, argc, argv);
  std::ostringstream md;
  nlohmann::json json;
  md << "| beams | pairs | field build [ms] | LF match [ms] | LF error [cm] | LF + prior [ms] | LF + prior error [cm] | "
        "ICP p2p [ms] | ICP error [cm] | ICP / LF | ICP / LF + prior | from truth: sub-cell [cm] | "
        "from truth: cell-centre field [cm] |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const scanmatch::MappingConfig mapping;
  scanmatch::MatchConfig match = mapping.match;  // the mapping's match, without its motion prior (the start is off)
  match.prior_sigma_m = match.prior_sigma_rad = 0.0;
  registration::IcpConfig icp;
  icp.metric = registration::IcpMetric::kPointToPoint;
  icp.kernel = registration::RobustKernel::kNone;
  icp.adaptive_limit = false;
  icp.max_correspondence_m = 0.5;
  icp.source_voxel_m = 0.0;
  icp.max_iterations = 50;
  icp.degeneracy_ratio = 1e-12;
  const Pose2 offset(0.05, -0.05, 0.03);  // start error: 5 cm, 5 cm, 1.7°
  for (const unsigned beams : {181u, 361u}) {
    const auto pairs = RoomPairs(beams);
    std::vector<scanmatch::FieldPyramid> pyramids;
    const double tb = CpuMs();
    for (const Pair& p : pairs)
      pyramids.push_back(scanmatch::BuildFieldPyramid({scanmatch::ToWorld(p.reference, p.T_ref)}, mapping.field,
                                                      mapping.pyramid_levels));
    const double build_ms = (CpuMs() - tb) / double(pairs.size());
    // The field's own bias: the match started at the true pose (no prior), on the sub-cell field
    // and on the cell-centre field (the seed's grid), mean position error over the pairs.
    double truth_err = 0.0, truth_err_centre = 0.0;
    scanmatch::LikelihoodFieldConfig centre = mapping.field, sub = mapping.field;
    centre.sub_cell = false;
    sub.sub_cell = true;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto& q = pairs[k].query.points_robot;
      const std::vector<scanmatch::WorldScan> ref = {scanmatch::ToWorld(pairs[k].reference, pairs[k].T_ref)};
      truth_err += PositionError(
          scanmatch::MatchScan(scanmatch::BuildFieldPyramid(ref, sub, mapping.pyramid_levels), q, pairs[k].T_query, match)
              .T_world_robot,
          pairs[k].T_query);
      const auto grid = scanmatch::BuildFieldPyramid({scanmatch::ToWorld(pairs[k].reference, pairs[k].T_ref)}, centre,
                                                     mapping.pyramid_levels);
      truth_err_centre +=
          PositionError(scanmatch::MatchScan(grid, q, pairs[k].T_query, match).T_world_robot, pairs[k].T_query);
    }
    std::vector<PointCloud> targets;
    for (const Pair& p : pairs) targets.push_back(Cloud(p.reference.points_robot, p.T_ref));
    std::vector<double> lf_ms, lfp_ms, icp_ms;
    double lf_err = 0.0, lfp_err = 0.0, icp_err = 0.0;
    for (int round = 0; round <= common.rounds; ++round) {
      double lf = 0.0, lfp = 0.0, ic = 0.0;
      lf_err = lfp_err = icp_err = 0.0;
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        const Pose2 start = pairs[k].T_query * offset;
        double t0 = CpuMs();
        const auto m = scanmatch::MatchScan(pyramids[k], pairs[k].query.points_robot, start, match);
        lf += CpuMs() - t0;
        lf_err += PositionError(m.T_world_robot, pairs[k].T_query);
        // As in mapping: a motion prior centred on the start whose σ is the start's error size
        // (5 cm, 0.03 rad), which lets the match skip the coarse levels it does not need.
        scanmatch::MotionPrior prior;
        prior.pose = start;
        prior.information.diagonal() << 1.0 / (0.05 * 0.05), 1.0 / (0.05 * 0.05), 1.0 / (0.03 * 0.03);
        t0 = CpuMs();
        const auto mp = scanmatch::MatchScan(pyramids[k], pairs[k].query.points_robot, prior, match);
        lfp += CpuMs() - t0;
        lfp_err += PositionError(mp.T_world_robot, pairs[k].T_query);
        const PointCloud source = Cloud(pairs[k].query.points_robot, Pose2());
        t0 = CpuMs();
        const auto r = registration::AlignIcp(source, targets[k], Pose3::FromPose2(start), icp);
        ic += CpuMs() - t0;
        const Eigen::Vector3d t = r.T_target_source.translation;
        icp_err += std::hypot(t.x() - pairs[k].T_query.x, t.y() - pairs[k].T_query.y);
      }
      if (round == 0) continue;  // warm-up
      lf_ms.push_back(lf / double(pairs.size()));
      lfp_ms.push_back(lfp / double(pairs.size()));
      icp_ms.push_back(ic / double(pairs.size()));
    }
    const double n = double(pairs.size());
    md << "| " << beams << " | " << pairs.size() << " | " << build_ms << " | " << Median(lf_ms) << " | "
       << 100.0 * lf_err / n << " | " << Median(lfp_ms) << " | " << 100.0 * lfp_err / n << " | " << Median(icp_ms)
       << " | " << 100.0 * icp_err / n << " | " << Median(icp_ms) / Median(lf_ms) << " | "
       << Median(icp_ms) / Median(lfp_ms) << " | " << 100.0 * truth_err / n << " | " << 100.0 * truth_err_centre / n
       << " |\n";
    json["match"][std::to_string(beams)] = {{"pairs", pairs.size()},          {"field_build_ms", build_ms},
                                            {"lf_match_ms", Median(lf_ms)},   {"lf_error_m", lf_err / n},
                                            {"lf_prior_match_ms", Median(lfp_ms)}, {"lf_prior_error_m", lfp_err / n},
                                            {"icp_match_ms", Median(icp_ms)}, {"icp_error_m", icp_err / n},
                                            {"from_truth_error_m", truth_err / n},
                                            {"from_truth_cell_centre_error_m", truth_err_centre / n}};
  }
  const std::filesystem::path intel =
      std::filesystem::path(FACET_SHARED_DATA_DIR) / "radish-carmen-corrected-2d-laser/data/carmen/intel-corrected.log.gz";
  if (std::filesystem::exists(intel)) {
    const io::CarmenLog log = io::ReadCarmenLog(intel);
    const scanmatch::LogScans scans = scanmatch::PrepareLogScans(log);
    std::vector<Pose2> prior;
    for (const auto& r : sensor::SimulateOdometry(scans.odometry, scans.times_s, {}, 1)) prior.push_back(r.pose);
    const double duration_s = scans.times_s.back() - scans.times_s.front();
    md << "\n| Intel log | scans | duration [s] | CPU [s] | real time / CPU time |\n|---|---|---|---|---|\n";
    for (const bool loops : {false, true}) {
      const double t0 = CpuMs();
      const auto e = scanmatch::EstimatePoses(scans.scans, prior, scans.robot_poses.front(), {}, {}, loops);
      const double s = (CpuMs() - t0) / 1000.0;
      json["intel"][loops ? "with_loop_closure" : "incremental"] = {
          {"scans", scans.scans.size()}, {"duration_s", duration_s}, {"processing_s", s},
          {"speedup", duration_s / s}, {"closures", e.loops.closures.size()}};
      md << "| " << (loops ? "incremental + loop closure" : "incremental") << " | " << scans.scans.size() << " | "
         << duration_s << " | " << s << " | " << duration_s / s << "× |\n";
    }
  } else {
    md << "\n(Intel log absent: " << intel.string() << ")\n";
  }
  WriteReport(common, "scanmatch", md.str(), json);
  return 0;
}
