// The registration benchmark: Facet's ICP (point to plane, point to point, generalized) against PCL 1.13
// IterativeClosestPoint and GeneralizedIterativeClosestPoint and Open3D registration_icp (point to
// point, point to plane) and registration_generalized_icp, on the same pairs, in one process,
// rounds interleaved, medians. Every method gets the same input: the source reduced to one point
// per voxel (bounding-box diagonal / 500, Facet's automatic voxel), the raw target, identity start,
// a 0.5 m correspondence limit (Facet's first limit, then adaptive; the peers' fixed) and 50
// iterations. Times include the peers' kd-trees, normals and covariances. Errors against the
// simulator's poses or small_gicp's published estimate. Run pinned to one core.
//
//   facet_bench_registration [--out DIR] [--rounds N]
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "facet/io/pcd.hpp"
#include "facet/registration/icp.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"
#include "../report.hpp"

#ifdef FACET_BENCH_WITH_PCL
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#endif
#ifdef FACET_BENCH_WITH_OPEN3D
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/GeneralizedICP.h>
#include <open3d/pipelines/registration/Registration.h>
#endif

namespace facet::bench {
namespace {

constexpr double kLimit = 0.5;
constexpr int kIterations = 50;

struct BenchPair {
  std::string name;
  PointCloud source;  ///< reduced to one point per voxel
  PointCloud target;
  Pose3 truth;
  std::string truth_name;
  std::optional<Pose3> second_truth;  ///< a second published estimate (the LiDAR pair's fast_gicp one)
};

PointCloud Voxelise(const PointCloud& c) {
  const BoundingBox box = c.Bounds();
  const double voxel = (box.max - box.min).norm() / 500.0;
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> cells;
  for (const auto& p : c.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = p.cast<double>();
    auto& cell = cells[{static_cast<long>(std::floor(q.x() / voxel)), static_cast<long>(std::floor(q.y() / voxel)),
                        static_cast<long>(std::floor(q.z() / voxel))}];
    if (cell.second == 0) cell.first = Eigen::Vector3d::Zero();
    cell.first += q;
    ++cell.second;
  }
  PointCloud out;
  for (const auto& [key, cell] : cells) out.points.push_back((cell.first / cell.second).cast<float>());
  out.width = static_cast<std::uint32_t>(out.size());
  return out;
}

BenchPair Simulated(const char* name, const sensor::RangeCameraConfig& camera) {
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  const auto path = sensor::RoomPath(room, 12);
  const Pose3 Tt = sensor::CameraPose(path[3]), Ts = sensor::CameraPose(path[5]);
  return {name, Voxelise(sensor::SimulateRangeCamera(caster, camera, Ts, 12)),
          sensor::SimulateRangeCamera(caster, camera, Tt, 11), Tt.Inverse() * Ts, "simulator", std::nullopt};
}

struct Run {
  Pose3 T;
  double ms = 0.0;
  bool ran = true;     ///< false: the method cannot run on this pair (see its note)
  std::string status;  ///< Facet's IcpStatus; empty for the peers
};
struct Method {
  std::string name;
  std::function<Run(const BenchPair&)> run;
};

// Process CPU time, not wall time: the VM is shared with other builds, and a preempted run must
// not count the other processes' time; all of this process's threads count (run with
// OMP_NUM_THREADS=1 and taskset -c 0 for one thread), the peers are timed the same way.
double CpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

template <class F>
Run Timed(F&& f) {
  const double t0 = CpuMs();
  const Pose3 T = f();
  return {T, CpuMs() - t0, true, {}};
}
Run TimedIcp(const std::function<registration::IcpResult()>& f) {
  const double t0 = CpuMs();
  const registration::IcpResult r = f();
  return {r.T_target_source, CpuMs() - t0, true, registration::ToString(r.status)};
}

// The point-to-plane target searches of the Facet rows. kVoxelPlanes: the target's voxel planes, at
// most 5000 source points per iteration; kUnchecked: the same without the symmetry check
// (IcpConfig::symmetry_check), to show what it costs; kAuto: IcpTargetSearch::kAuto (the voxel
// planes, and the kd-tree again when they do not converge); kProjective: IcpTargetSearch::kProjective
// at the default settings otherwise (every source point); kProjective5000: the same on at most 5000
// source points, as the voxel-plane row. The projective row is IcpConfig's default search (since
// session 16), the one `facet register` uses without --search; the kd-tree row is the exact search
// (and the default's fallback for targets that are not range images, as the LiDAR pair).
enum class Search { kKdTree, kVoxelPlanes, kUnchecked, kAuto, kProjective, kProjective5000 };

Method FacetIcp(registration::IcpMetric metric, Search search = Search::kKdTree) {
  const char* name = search == Search::kAuto          ? "facet point-to-plane, auto (voxel planes, else kd-tree)"
                     : search == Search::kVoxelPlanes ? "facet point-to-plane, voxel planes"
                     : search == Search::kUnchecked   ? "facet point-to-plane, voxel planes, no symmetry check"
                     : search == Search::kProjective  ? "facet point-to-plane, projective"
                     : search == Search::kProjective5000 ? "facet point-to-plane, projective, 5000 points"
                     : metric == registration::IcpMetric::kPointToPlane ? "facet point-to-plane, kd-tree"
                     : metric == registration::IcpMetric::kPlaneToPlane
                         ? "facet generalized ICP (plane to plane), kd-tree"
                         : "facet point-to-point (Horn)";
  return {name, [metric, search](const BenchPair& p) {
            return TimedIcp([&] {
              registration::IcpConfig c;
              c.metric = metric;
              c.symmetry_check = search != Search::kUnchecked;
              switch (search) {
                case Search::kVoxelPlanes:
                case Search::kUnchecked:
                  c.target_search = registration::IcpTargetSearch::kVoxelPlanes;
                  c.max_match_points = 5000;
                  break;
                case Search::kAuto: c.target_search = registration::IcpTargetSearch::kAuto; break;
                case Search::kProjective: c.target_search = registration::IcpTargetSearch::kProjective; break;
                case Search::kProjective5000:
                  c.target_search = registration::IcpTargetSearch::kProjective;
                  c.max_match_points = 5000;
                  break;
                case Search::kKdTree:
                  c.target_search = registration::IcpTargetSearch::kKdTree;  // the exact search, whatever the default
                  break;
              }
              c.source_voxel_m = 0.0;  // already reduced, as for the peers
              c.max_correspondence_m = kLimit;
              c.max_iterations = kIterations;
              return registration::AlignIcp(p.source, p.target, Pose3(), c);
            });
          }};
}

#ifdef FACET_BENCH_WITH_PCL
pcl::PointCloud<pcl::PointXYZ>::Ptr PclCloud(const PointCloud& c) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : c.points)
    if (p.allFinite()) out->points.emplace_back(p.x(), p.y(), p.z());
  out->width = static_cast<std::uint32_t>(out->size());
  out->height = 1;
  return out;
}

// PCL's ICP and GICP share their interface.
template <class Icp>
Method PclIcp(const char* name) {
  return {name, [](const BenchPair& p) {
            const auto src = PclCloud(p.source), tgt = PclCloud(p.target);
            return Timed([&] {
              Icp icp;
              icp.setInputSource(src);
              icp.setInputTarget(tgt);
              icp.setMaxCorrespondenceDistance(kLimit);
              icp.setMaximumIterations(kIterations);
              pcl::PointCloud<pcl::PointXYZ> aligned;
              icp.align(aligned);
              return Pose3::FromMatrix(icp.getFinalTransformation().template cast<double>());
            });
          }};
}
#endif

#ifdef FACET_BENCH_WITH_OPEN3D
namespace reg = open3d::pipelines::registration;

open3d::geometry::PointCloud Open3dCloud(const PointCloud& c) {
  open3d::geometry::PointCloud out;
  for (const auto& p : c.points)
    if (p.allFinite()) out.points_.push_back(p.cast<double>());
  return out;
}

// kind: 0 point to point, 1 point to plane (target normals, k = 20), 2 generalized ICP.
Method Open3dIcp(const char* name, int kind) {
  return {name, [kind](const BenchPair& p) {
            // Debian's Open3D 0.16 aborts (an Eigen assertion in its covariance code) in
            // registration_generalized_icp on the real LiDAR pair: left out there.
            if (kind == 2 && p.name == "gicp LiDAR pair (70k points)") return Run{Pose3(), 0.0, false, {}};
            const reg::ICPConvergenceCriteria criteria(1e-6, 1e-6, kIterations);
            return Timed([&] {
              auto src = Open3dCloud(p.source), tgt = Open3dCloud(p.target);
              const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
              if (kind == 0)
                return Pose3::FromMatrix(
                    reg::RegistrationICP(src, tgt, kLimit, I, reg::TransformationEstimationPointToPoint(), criteria)
                        .transformation_);
              if (kind == 1) {
                tgt.EstimateNormals(open3d::geometry::KDTreeSearchParamKNN(20));
                return Pose3::FromMatrix(
                    reg::RegistrationICP(src, tgt, kLimit, I, reg::TransformationEstimationPointToPlane(), criteria)
                        .transformation_);
              }
              src.EstimateCovariances(open3d::geometry::KDTreeSearchParamKNN(20));
              tgt.EstimateCovariances(open3d::geometry::KDTreeSearchParamKNN(20));
              return Pose3::FromMatrix(reg::RegistrationGeneralizedICP(src, tgt, kLimit, I,
                                                                       reg::TransformationEstimationForGeneralizedICP(),
                                                                       criteria)
                                           .transformation_);
            });
          }};
}
#endif

std::vector<Method> Methods() {
  std::vector<Method> m;
  m.push_back(FacetIcp(registration::IcpMetric::kPointToPlane, Search::kVoxelPlanes));
  m.push_back(FacetIcp(registration::IcpMetric::kPointToPlane, Search::kUnchecked));
  m.push_back(FacetIcp(registration::IcpMetric::kPointToPlane));
  m.push_back(FacetIcp(registration::IcpMetric::kPointToPlane, Search::kAuto));
  m.push_back(FacetIcp(registration::IcpMetric::kPointToPlane, Search::kProjective));
  m.push_back(FacetIcp(registration::IcpMetric::kPointToPlane, Search::kProjective5000));
  m.push_back(FacetIcp(registration::IcpMetric::kPointToPoint));
  m.push_back(FacetIcp(registration::IcpMetric::kPlaneToPlane));
#ifdef FACET_BENCH_WITH_PCL
  m.push_back(PclIcp<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>("pcl IterativeClosestPoint"));
  m.push_back(PclIcp<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>(
      "pcl GeneralizedIterativeClosestPoint"));
#endif
#ifdef FACET_BENCH_WITH_OPEN3D
  m.push_back(Open3dIcp("open3d registration_icp point-to-point", 0));
  m.push_back(Open3dIcp("open3d registration_icp point-to-plane", 1));
  m.push_back(Open3dIcp("open3d registration_generalized_icp", 2));
#endif
  return m;
}

Pose3 ReadMatrix(const std::filesystem::path& path) {
  std::ifstream in(path);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) in >> m(r, c);
  return Pose3::FromMatrix(m);
}

int Main(int argc, char** argv) {
  CLI::App app("Facet's ICP against PCL and Open3D on the same pairs");
  CommonOptions options;
  AddCommonOptions(app, options);
  std::string only;
  app.add_option("--only", only,
                 "run only the methods whose name contains this text (e.g. facet, for profiling); NAME$: "
                 "only the method named NAME");
  std::string pair_filter;
  app.add_option("--pair", pair_filter, "run only the pairs whose name contains this text (SR-3000, Kinect, LiDAR)");
  CLI11_PARSE(app, argc, argv);
  auto wanted = [&](const char* name) { return std::string(name).find(pair_filter) != std::string::npos; };
  std::vector<BenchPair> pairs;
  if (wanted("sim SR-3000 room, 25k-point frames"))
    pairs.push_back(Simulated("sim SR-3000 room, 25k-point frames", sensor::Sr3000Camera()));
  if (wanted("sim Kinect room, 307k-point frames"))
    pairs.push_back(Simulated("sim Kinect room, 307k-point frames", sensor::KinectCamera()));
  const std::filesystem::path gicp = std::filesystem::path(FACET_SHARED_DATA_DIR) / "gicp-lidar-scan-pair";
  if (wanted("gicp LiDAR pair (70k points)") && std::filesystem::exists(gicp / "data/251371071.pcd"))
    pairs.push_back({"gicp LiDAR pair (70k points)", Voxelise(io::ReadPcd(gicp / "data/251371071.pcd")),
                     io::ReadPcd(gicp / "data/251370668.pcd"), ReadMatrix(gicp / "small_gicp/T_target_source.txt"),
                     "small_gicp's estimate", ReadMatrix(gicp / "data/relative.txt")});
  // The same pair with the target reduced too (each cloud to its own diagonal / 500, about 19 cm),
  // as fast_gicp's test reduces both to 0.2 m: covariances and normals of the raw target's 20 nearest
  // lie along one scan ring (nearly collinear), of the reduced target across several rings.
  if (wanted("gicp LiDAR pair, both reduced") && std::filesystem::exists(gicp / "data/251371071.pcd"))
    pairs.push_back({"gicp LiDAR pair, both reduced", Voxelise(io::ReadPcd(gicp / "data/251371071.pcd")),
                     Voxelise(io::ReadPcd(gicp / "data/251370668.pcd")), ReadMatrix(gicp / "small_gicp/T_target_source.txt"),
                     "small_gicp's estimate", ReadMatrix(gicp / "data/relative.txt")});
  std::vector<Method> methods = Methods();
  // --only NAME$: the method named exactly NAME (a name that is a prefix of another, for profiling one row).
  const bool exact = !only.empty() && only.back() == '$';
  if (exact) only.pop_back();
  std::erase_if(methods, [&](const Method& m) {
    return exact ? m.name != only : m.name.find(only) == std::string::npos;
  });
  if (methods.empty()) {
    std::fprintf(stderr, "no method name contains '%s'\n", only.c_str());
    return 2;
  }
  std::ostringstream md;
  md << "| pair | source points (reduced) | target points | method | median ms | × first method |"
        " translation error cm | rotation error deg | against | second estimate cm / deg | status |\n"
     << "|---|---:|---:|---|---:|---:|---:|---:|---|---:|---|\n";
  nlohmann::json json = nlohmann::json::array();
  for (const BenchPair& p : pairs) {
    std::vector<std::vector<double>> times(methods.size());
    std::vector<Pose3> result(methods.size());
    std::vector<bool> ran(methods.size(), true);
    std::vector<std::string> status(methods.size());
    for (int round = 0; round <= options.rounds; ++round)
      for (std::size_t m = 0; m < methods.size(); ++m) {
        if (round == 0) std::fprintf(stderr, "%s: %s\n", p.name.c_str(), methods[m].name.c_str());
        const Run r = methods[m].run(p);
        ran[m] = r.ran;
        result[m] = r.T;
        status[m] = r.status;
        if (round > 0) times[m].push_back(r.ms);
      }
    double base = 0.0;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      if (!ran[m]) {
        md << "| " << p.name << " | " << p.source.size() << " | " << p.target.CountValid() << " | " << methods[m].name
           << " | aborts | – | – | – | " << p.truth_name << " | – | |\n";
        continue;
      }
      std::sort(times[m].begin(), times[m].end());
      const double t = times[m][times[m].size() / 2];
      if (m == 0) base = t;
      const double dt = 100.0 * TranslationDistanceBetween(result[m], p.truth);
      const double dr = RotationAngleBetween(result[m], p.truth) * 180.0 / 3.14159265358979323846;
      char line[512];
      char second[64] = "–";
      double dt2 = 0.0, dr2 = 0.0;
      if (p.second_truth) {
        dt2 = 100.0 * TranslationDistanceBetween(result[m], *p.second_truth);
        dr2 = RotationAngleBetween(result[m], *p.second_truth) * 180.0 / 3.14159265358979323846;
        std::snprintf(second, sizeof second, "%.2f / %.3f", dt2, dr2);
      }
      std::snprintf(line, sizeof line, "| %s | %zu | %zu | %s | %.1f | %.2f | %.2f | %.3f | %s | %s | %s |\n",
                    p.name.c_str(), p.source.size(), p.target.CountValid(), methods[m].name.c_str(), t, t / base, dt,
                    dr, p.truth_name.c_str(), second, status[m].c_str());
      md << line;
      std::fputs(line, stderr);
      nlohmann::json row = {{"pair", p.name},
                            {"method", methods[m].name},
                            {"median_ms", t},
                            {"translation_error_m", dt / 100},
                            {"rotation_error_deg", dr},
                            {"source_points", p.source.size()},
                            {"target_points", p.target.CountValid()}};
      if (p.second_truth) {
        row["second_translation_error_m"] = dt2 / 100;
        row["second_rotation_error_deg"] = dr2;
      }
      if (!status[m].empty()) row["status"] = status[m];
      json.push_back(row);
    }
  }
  WriteReport(options, "registration", md.str(), json);
  return 0;
}

}  // namespace
}  // namespace facet::bench

int main(int argc, char** argv) { return facet::bench::Main(argc, argv); }
