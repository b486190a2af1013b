#include "facet/registration/icp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "facet/core/validate.hpp"
#include "facet/registration/horn.hpp"
#include "facet/registration/normals.hpp"
#include "facet/search/kd_tree.hpp"
#include "gicp_steps.hpp"
#include "pose_cycle.hpp"
#include "projective.hpp"
#include "robust.hpp"
#include "source_levels.hpp"
#include "voxel_planes.hpp"

namespace facet::registration {

std::string ToString(IcpStatus status) {
  switch (status) {
    case IcpStatus::kConverged: return "converged";
    case IcpStatus::kMaxIterations: return "max_iterations";
    case IcpStatus::kTooFewPoints: return "too_few_points";
    case IcpStatus::kNoOverlap: return "no_overlap";
    case IcpStatus::kDegenerate: return "degenerate";
    case IcpStatus::kMisaligned: return "misaligned";
    case IcpStatus::kAmbiguous: return "ambiguous";
  }
  return "unknown";
}

void Validate(const IcpConfig& c) {
  auto fail = [](const char* field, const std::string& want, double got) {
    throw std::invalid_argument(std::string("IcpConfig.") + field + " must be " + want + ", got " +
                                std::to_string(got));
  };
  auto positive = [&](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v)) fail(field, "finite and > 0", v);
  };
  positive(c.max_correspondence_m, "max_correspondence_m");
  positive(c.adaptive_sigmas, "adaptive_sigmas");
  positive(c.min_correspondence_m, "min_correspondence_m");
  if (c.min_correspondence_m > c.max_correspondence_m)
    fail("min_correspondence_m", "<= max_correspondence_m", c.min_correspondence_m);
  if (!(c.kernel_scale_m >= 0.0) || !std::isfinite(c.kernel_scale_m)) fail("kernel_scale_m", "finite and >= 0", c.kernel_scale_m);
  if (c.max_iterations < 1 || c.max_iterations > 100000)
    fail("max_iterations", "in 1..100000", static_cast<double>(c.max_iterations));
  positive(c.translation_tolerance_m, "translation_tolerance_m");
  positive(c.rotation_tolerance_rad, "rotation_tolerance_rad");
  if (c.normal_neighbors < 3 || c.normal_neighbors > 64)
    fail("normal_neighbors", "in 3..64", static_cast<double>(c.normal_neighbors));
  if (!std::isfinite(c.source_voxel_m)) fail("source_voxel_m", "finite", c.source_voxel_m);
  if (!(c.min_overlap > 0.0 && c.min_overlap <= 1.0)) fail("min_overlap", "in (0, 1]", c.min_overlap);
  positive(c.degeneracy_ratio, "degeneracy_ratio");
  if (!(c.limit_shrink > 0.0 && c.limit_shrink <= 1.0)) fail("limit_shrink", "in (0, 1]", c.limit_shrink);
  RequireConfig("IcpConfig", c.symmetry_margin >= 0.0 && c.symmetry_margin < 1.0, "symmetry_margin", c.symmetry_margin,
                "in [0, 1)");
  if (c.max_source_points < 6) fail("max_source_points", ">= 6", static_cast<double>(c.max_source_points));
  constexpr const char* kName = "IcpConfig";
  RequireConfig(kName, c.plane_cell_voxels > 0.0 && std::isfinite(c.plane_cell_voxels), "plane_cell_voxels",
                c.plane_cell_voxels, "finite and > 0");
  RequireConfig(kName, c.coarse_match_points >= 6, "coarse_match_points", static_cast<double>(c.coarse_match_points),
                ">= 6");
  RequireConfig(kName, c.plane_min_points >= 3, "plane_min_points", static_cast<double>(c.plane_min_points), ">= 3");
  RequireConfig(kName, c.auto_plane_points >= 6, "auto_plane_points",
                static_cast<double>(c.auto_plane_points), ">= 6");
  RequireConfig(kName, c.projective_levels >= 1 && c.projective_levels <= 8, "projective_levels",
                static_cast<double>(c.projective_levels), "in 1..8");
  RequireConfig(kName, c.max_match_points == 0 || c.max_match_points >= 6, "max_match_points",
                static_cast<double>(c.max_match_points), "0 or >= 6");
  RequireConfig(kName, c.gicp_epsilon > 0.0 && c.gicp_epsilon < 1.0, "gicp_epsilon", c.gicp_epsilon, "in (0, 1)");
}

namespace {

constexpr double kIcpPi = 3.14159265358979323846;
constexpr double kMaxRotationStep = 10.0 * kIcpPi / 180.0;  ///< [rad] per point-to-plane step
constexpr double kDistinctRad = 10.0 * kIcpPi / 180.0;      ///< symmetry check: a different minimum [rad]
constexpr std::size_t kSymmetryProbePoints = 1000;         ///< symmetry check: source points per alternative
constexpr std::size_t kSymmetryProbeIterations = 30;       ///< symmetry check: iterations per alternative
/// Symmetry check: of those, the points of the far phase (nearest cell centroids, a kd-tree query
/// each): a fifth, as the main run's far phase takes coarse_match_points (1000) of max_match_points
/// (5000). The far phase was 60 % of the check's instructions with all 1000.
constexpr std::size_t kSymmetryProbeFarPoints = 200;
/// kProjective's near phase is settled once a Gauss–Newton step lowers χ² (in units of the residual
/// variance) by less than this [-]: a change of χ² much below 1 is not statistically meaningful
/// (Press et al., Numerical Recipes, 3rd ed., §15.5.2, who suggest stopping at 0.01–0.1 absolute);
/// the step is then under 0.32 standard deviations of the pose. The coarse levels' 1
/// (detail::kCoarseLevelChi2) was measured here and not kept (docs/registration.md, "Session 17, round
/// 2"): one to three iterations fewer, but the stop bounds the last step, not the distance still to
/// go: the room pair's full-resolution and coarse-to-fine poses end 1.8–2.4 σ apart instead of
/// 0.7–1.8 σ, and the real SR4000 static pairs come out worse in 8 of 9 (mean 1.34 → 1.39 mm).
constexpr double kMinChi2Decrease = 0.1;
/// kProjective's near phase is also settled when the pose comes back to within one standard
/// deviation (a squared Mahalanobis length under σ²·H⁻¹ below this [-]) of one of its last four
/// poses: over those iterations it moved by less than its own uncertainty (Δχ² = 1, the 68 %
/// interval of one parameter, Numerical Recipes §15.6).
constexpr double kMaxReturnSqSigmas = 1.0;


// The valid source points, or the centroid of each occupied voxel (in order of first occurrence,
// so the result is deterministic).
std::vector<Eigen::Vector3d> ReduceSource(const PointCloud& cloud, double voxel) {
  std::vector<Eigen::Vector3d> out;
  if (voxel <= 0.0) {
    for (const auto& p : cloud.points)
      if (p.allFinite()) out.push_back(p.cast<double>());
    return out;
  }
  struct Acc {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t n = 0;
  };
  std::vector<Acc> acc;
  detail::CellIndex slot(cloud.points.size() / 2);
  const double inv_voxel = 1.0 / voxel;
  for (const auto& p : cloud.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = p.cast<double>();
    const std::uint32_t s = slot.Insert(detail::PackCell(detail::CellOf(q, inv_voxel)));
    if (s == acc.size()) acc.emplace_back();
    acc[s].sum += q;
    ++acc[s].n;
  }
  out.reserve(acc.size());
  for (const Acc& a : acc) out.push_back(a.sum / static_cast<double>(a.n));
  return out;
}

// Whether `cloud` holds at least `n` valid points; stops at the n-th (PointCloud::CountValid, a call
// per point over a Kinect target's 307 k pixels, was 9.6 M instructions, 1.3 % of the bench call).
bool HasValidPoints(const PointCloud& cloud, std::size_t n) {
  std::size_t found = 0;
  for (const Eigen::Vector3f& p : cloud.points)
    if (IsFinite(p) && ++found >= n) return true;
  return n == 0;
}

// At most `most` of `points`, every n-th: deterministic, spread like the reduction's order.
std::vector<Eigen::Vector3d> EveryNth(const std::vector<Eigen::Vector3d>& points, std::size_t most) {
  if (points.size() <= most) return points;
  const std::size_t stride = (points.size() + most - 1) / most;
  std::vector<Eigen::Vector3d> out;
  out.reserve(most);
  for (std::size_t i = 0; i < points.size(); i += stride) out.push_back(points[i]);
  return out;
}

// The automatic voxel: the bounding-box diagonal / 500 (0 for an empty or single-point cloud).
double AutomaticVoxel(const PointCloud& cloud) {
  const BoundingBox box = cloud.Bounds();
  return box.empty() ? 0.0 : (box.max - box.min).norm() / 500.0;
}


struct Pair {
  Eigen::Vector3d p;        ///< source point (source frame)
  Eigen::Vector3d p_world;  ///< T·p
  Eigen::Vector3d q;        ///< closest target point
  Eigen::Vector3f n;        ///< target normal there (NaN: none)
  double distance = 0.0;
  double prior = 1.0;  ///< weight factor before the kernel
  double residual = 0.0;  ///< n · (p_world − q) (point to plane) or the distance (point to point) [m]
};

// Smallest over largest eigenvalue of the point-to-plane normal matrix of the pairs, in coordinates
// centred on their centroid and with rotations scaled by the RMS radius (so both blocks are in m).
// With `planes` (kVoxelPlanes), each pair's normal is that of the finest plane around it with at
// least `support` points, the support of the kd-tree search's k-NN normals; pairs without one are
// left out. The normals of finest cells (about 9 points) are noisier, and noise in the normals adds
// constraint that the surfaces do not give: measured on the simulated CamCube room pair 1 → 0,
// 0.0185 at a pose slid 30 cm along the far wall, reported converged, where the kd-tree's 20-NN
// normals give 0.0032; these planes give 0.0025 at the pose the voxel planes stop at.
double Conditioning(const std::vector<Pair>& matched, const detail::VoxelPlanes* planes,
                    std::size_t support) {
  std::vector<Pair> supported;
  if (planes != nullptr) {
    supported.reserve(matched.size());
    for (const Pair& pr : matched) {
      const detail::PlaneMatch pm = planes->FindWithSupport(pr.p_world, support);
      if (pm.plane == nullptr) continue;
      supported.push_back(pr);
      supported.back().n = pm.plane->normal;
    }
  }
  const std::vector<Pair>& pairs = planes != nullptr ? supported : matched;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const Pair& pr : pairs)
    if (pr.n.allFinite()) {
      c += pr.p_world;
      ++n;
    }
  if (n < 6) return 0.0;
  c /= static_cast<double>(n);
  double radius_sq = 0.0;
  for (const Pair& pr : pairs)
    if (pr.n.allFinite()) radius_sq += (pr.p_world - c).squaredNorm();
  const double L = std::sqrt(radius_sq / static_cast<double>(n));
  if (!(L > 0.0)) return 0.0;
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (const Pair& pr : pairs) {
    if (!pr.n.allFinite()) continue;
    const Eigen::Vector3d nn = pr.n.cast<double>();
    Eigen::Matrix<double, 6, 1> J;
    J << (pr.p_world - c).cross(nn) / L, nn;
    H.noalias() += J * J.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(H, Eigen::EigenvaluesOnly);
  const double top = es.eigenvalues()(5);
  return top > 0.0 ? std::max(0.0, es.eigenvalues()(0)) / top : 0.0;
}

}  // namespace

namespace {

// The target as the iterations search it: a kd-tree of its (reduced) points with their normals, or
// (kVoxelPlanes) its cells' planes with a kd-tree of the cells' centroids for the far phase.
struct Matcher {
  bool to_plane = true;
  bool use_planes = false;
  PointCloud tgt;  ///< the kd-tree's points: the target's, or the planes' anchors
  std::unique_ptr<search::KdTree> tree;
  NormalEstimate normals;
  std::optional<detail::VoxelPlanes> planes;
  /// kProjective: the target's image, the near phase's partners (the far phase and the symmetry
  /// check run on `planes`, as kVoxelPlanes).
  std::optional<detail::ProjectiveTarget> projective;
};

// The voxel planes of `target_points` with their anchors' kd-tree; empty `planes` when the target
// holds fewer than 6 planar cells.
void BuildPlanes(Matcher& m, const std::vector<Eigen::Vector3d>& target_points, double scale, const IcpConfig& config,
                 const Eigen::Vector3d& viewpoint) {
  m.use_planes = true;
  m.planes.emplace(target_points, config.plane_cell_voxels * scale, config.max_correspondence_m, config.plane_min_points,
                   viewpoint);
  if (m.planes->finest().size() < 6) return;
  for (const Eigen::Vector3d& a : m.planes->anchors()) m.tgt.points.push_back(a.cast<float>());
  m.tgt.width = static_cast<std::uint32_t>(m.tgt.points.size());
  m.tree = std::make_unique<search::KdTree>(m.tgt);
}

// What the iterations ended with.
struct Outcome {
  Pose3 T;
  std::vector<Pair> pairs;  ///< of the last iteration
  std::size_t iterations = 0, inliers = 0, active_points = 0;
  double overlap = 0.0, rmse_m = 0.0, limit_m = 0.0;
  double spread = 0.0;  ///< kMadToSigma (1.4826) · median pair distance of the last iteration [m]
  bool settled = false, lost = false;
};

// The ICP iterations from `initial`: `src` matched each iteration, `src_far` (kVoxelPlanes) while far.
// `probe` (the symmetry check's re-alignments, scored by a fit share within max(5 cm, 2 voxels)): stop
// once settled on the planes to 100 × the tolerances (1 mm / 0.06°), without the thin-plane phase.
Outcome Iterate(const Matcher& m, const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& src_far,
                const Pose3& initial, const IcpConfig& config, bool probe = false) {
  Outcome o;
  Pose3 T = initial;
  double limit = config.max_correspondence_m;
  std::vector<Pair>& pairs = o.pairs;
  search::Neighbor nb;
  std::vector<double> distances, abs_r, weights;
  // kVoxelPlanes, kProjective far from the solution: nearest cell centroids for a subset (IcpTargetSearch).
  // kProjective's near phase on its image; its symmetry-check probes stay on the planes.
  const bool projective = m.projective.has_value() && !probe;
  bool far = m.use_planes;
  // kVoxelPlanes once settled on the pyramid: a last phase that solves without the pairs whose plane
  // came from a coarser cell and is thicker than the typical finest plane (such a plane averages over
  // an edge or a corner of the room: 7.4 mm → 0.95 mm on the inverse SR-3000 pair); coarser planes as
  // thin stay (a LiDAR's finest cells hold one or two scan lines: dropping every coarser plane left the
  // real pair dithering at 0.95 cm instead of converging at 0.76 cm). The dropped pairs still count
  // for the overlap and the conditioning.
  bool thin_only = false;
  // kProjective's near phase, coarse to fine (detail::SourceLevels): `level` > 0 on a subsample.
  const detail::SourceLevels levels(src, projective ? config.projective_levels : 1, config.coarse_match_points);
  std::size_t level = levels.coarsest();
  detail::PoseCycle recent(4);  // the poses before the last 4 steps
  for (std::size_t it = 0; it < config.max_iterations; ++it) {
    o.iterations = it + 1;
    pairs.clear();
    const double limit_sq = limit * limit;
    const std::vector<Eigen::Vector3d>& active = far ? src_far : levels.at(level);
    o.active_points = active.size();
    const Eigen::Matrix3d R = T.rotation.toRotationMatrix();  // one matrix per iteration, not a quaternion per point
    for (const Eigen::Vector3d& p : active) {
      const Eigen::Vector3d pw = R * p + T.translation;
      if (far) {
        // The nearest anchor within the limit (the bound prunes the kd-tree search), its cell's plane.
        if (!m.tree->NearestWithin(pw.cast<float>(), static_cast<float>(limit_sq), nb) ||
            !(static_cast<double>(nb.squared_distance) <= limit_sq))
          continue;
        const Eigen::Vector3d& q = m.planes->anchors()[nb.index];
        const detail::PlaneMatch pm = m.planes->Find(q);
        if (pm.plane == nullptr) continue;
        pairs.push_back({p, pw, q, pm.plane->normal, std::sqrt(nb.squared_distance), 1.0,
                         pm.plane->normal.cast<double>().dot(pw - q)});
        continue;
      }
      if (projective) {  // the nearest pixel around the projection, its patch's plane
        double d2 = 0.0;
        const std::ptrdiff_t pixel = m.projective->Nearest(pw, limit_sq, d2);
        if (pixel < 0) continue;
        const detail::PixelPlane& pp = m.projective->Plane(static_cast<std::size_t>(pixel));
        if (!IsFinite(pp.normal)) continue;
        const Eigen::Vector3d q = m.projective->Point(static_cast<std::size_t>(pixel));
        pairs.push_back({p, pw, q, pp.normal, std::sqrt(d2), 1.0, pp.normal.cast<double>().dot(pw - q)});
        continue;
      }
      if (m.use_planes) {
        // The plane distance is the pair's distance; the centroid may lie up to a cell away.
        const detail::PlaneMatch pm = m.planes->Find(pw);
        if (pm.plane == nullptr) continue;
        const double signed_d = pm.plane->normal.cast<double>().dot(pw - pm.plane->centroid);
        const double d = std::abs(signed_d);
        const double reach = limit + 1.7320508075688772 * pm.cell_m;
        if (!(d <= limit) || (pw - pm.plane->centroid).squaredNorm() > reach * reach) continue;
        // The last phase drops a coarser cell's plane thicker than the typical finest one (it spans an
        // edge or a corner); a coarser plane as thin is the same surface, seen over more scan lines.
        const bool thick = pm.cell_m > m.planes->cell_m() && pm.plane->sigma2 > m.planes->typical_sigma2();
        const double prior = thin_only && thick ? 0.0 : 1.0;
        pairs.push_back({p, pw, pm.plane->centroid, pm.plane->normal, d, prior, signed_d});
        continue;
      }
      if (!m.tree->NearestWithin(pw.cast<float>(), static_cast<float>(limit_sq), nb) ||
          !(static_cast<double>(nb.squared_distance) <= limit_sq))
        continue;
      const Eigen::Vector3f& n = m.normals.normals[nb.index];
      if (m.to_plane && !IsFinite(n)) continue;
      const Eigen::Vector3d q = m.tgt.points[nb.index].cast<double>();
      const double distance = std::sqrt(nb.squared_distance);
      pairs.push_back({p, pw, q, n, distance, 1.0, m.to_plane ? n.cast<double>().dot(pw - q) : distance});
    }
    o.inliers = pairs.size();
    o.overlap = static_cast<double>(pairs.size()) / static_cast<double>(active.size());
    o.limit_m = limit;
    if (pairs.size() < 6 || o.overlap < config.min_overlap) {
      o.lost = true;
      break;
    }
    if (thin_only) {  // too few thin-plane pairs for a solve of their own: all of them
      const auto thin = static_cast<std::size_t>(
          std::count_if(pairs.begin(), pairs.end(), [](const Pair& pr) { return pr.prior > 0.0; }));
      if (thin < std::max<std::size_t>(6, pairs.size() / 10))
        for (Pair& pr : pairs) pr.prior = 1.0;
    }
    // On the planes |residual| is the pair distance, so one median serves the kernel and the spread.
    const bool residual_is_distance = m.use_planes && !far && !projective;
    double median_distance = -1.0;  // < 0: not computed yet
    double k = config.kernel_scale_m;
    if (k == 0.0) {
      abs_r.resize(pairs.size());
      for (std::size_t i = 0; i < pairs.size(); ++i) abs_r[i] = std::abs(pairs[i].residual);
      const double median_abs_r = detail::MedianInPlace(abs_r);
      if (residual_is_distance) median_distance = median_abs_r;
      k = detail::AutoKernelScale(config.kernel, median_abs_r);
    }
    weights.resize(pairs.size());
    double sq = 0.0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      weights[i] = pairs[i].prior * detail::KernelWeight(config.kernel, pairs[i].residual, k);
      sq += pairs[i].residual * pairs[i].residual;
    }
    o.rmse_m = std::sqrt(sq / static_cast<double>(pairs.size()));
    Pose3 next = T;
    // kProjective's near phase: the step's size against the pose's own noise (below).
    double step_sq_sigmas = std::numeric_limits<double>::infinity();
    Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // H / σ² (kProjective near)
    if (m.to_plane) {
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      double sum_w = 0.0, sum_wr2 = 0.0;
      // H = Σ (w J) Jᵀ, only its upper triangle (all that the solve and the information read), kept
      // by diagonals: d_k(i) = Σ (w J)(i) · J(i + k), elementwise products of shifted segments in
      // packets held in registers. Each entry is the product and sum the full outer product formed
      // (H.noalias() += wJ Jᵀ, in the same order), so H keeps its bits; the outer product spilled its 36
      // entries to memory every pair: 149 instructions a pair on the Kinect call (callgrind, session 17).
      Eigen::Array<double, 6, 1> d0 = Eigen::Array<double, 6, 1>::Zero();
      Eigen::Array<double, 5, 1> d1 = Eigen::Array<double, 5, 1>::Zero();
      Eigen::Array<double, 4, 1> d2 = Eigen::Array<double, 4, 1>::Zero();
      Eigen::Array<double, 3, 1> d3 = Eigen::Array<double, 3, 1>::Zero();
      Eigen::Array<double, 2, 1> d4 = Eigen::Array<double, 2, 1>::Zero();
      double d5 = 0.0;
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        sum_w += weights[i];
        sum_wr2 += weights[i] * pairs[i].residual * pairs[i].residual;
        const Eigen::Vector3d n = pairs[i].n.cast<double>();
        Eigen::Matrix<double, 6, 1> J;
        J << pairs[i].p_world.cross(n), n;
        const Eigen::Array<double, 6, 1> wJ = weights[i] * J.array();
        const Eigen::Array<double, 6, 1> Ja = J.array();
        d0 += wJ * Ja;
        d1 += wJ.head<5>() * Ja.tail<5>();
        d2 += wJ.head<4>() * Ja.tail<4>();
        d3 += wJ.head<3>() * Ja.tail<3>();
        d4 += wJ.head<2>() * Ja.tail<2>();
        d5 += wJ(0) * Ja(5);
        g.noalias() += weights[i] * pairs[i].residual * J;
      }
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      for (int e = 0; e < 6; ++e) {
        H(e, e) = d0(e);
        if (e < 5) H(e, e + 1) = d1(e);
        if (e < 4) H(e, e + 2) = d2(e);
        if (e < 3) H(e, e + 3) = d3(e);
        if (e < 2) H(e, e + 4) = d4(e);
      }
      H(0, 5) = d5;
      Eigen::Matrix<double, 6, 1> x = H.selfadjointView<Eigen::Upper>().ldlt().solve(-g);
      if (!x.allFinite()) break;  // singular: the conditioning test reports it
      // The Gauss–Newton step's predicted decrease of χ² = Σ w r² / σ² (σ² the weighted residual
      // variance): xᵀHx / σ², also the step's squared Mahalanobis length under the pose's
      // covariance σ²·H⁻¹.
      if (projective && !far && sum_w > 0.0 && sum_wr2 > 0.0) {
        information = H.selfadjointView<Eigen::Upper>();
        information /= sum_wr2 / sum_w;
        step_sq_sigmas = x.dot(information * x);
      }
      // Trust region: far from the solution the linearisation (small angles, closest points as
      // fixed partners) overshoots; steps beyond 10° or the distance limit are shortened.
      const double scale = std::min({1.0, kMaxRotationStep / std::max(x.head<3>().norm(), 1e-300),
                                     limit / std::max(x.tail<3>().norm(), 1e-300)});
      x *= scale;
      const Eigen::Vector3d w = x.head<3>();
      const double angle = w.norm();
      const Eigen::Quaterniond dq =
          angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle)) : Eigen::Quaterniond::Identity();
      next = Pose3(dq, x.tail<3>()) * T;
    } else {
      std::vector<Eigen::Vector3d> ps(pairs.size()), qs(pairs.size());
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        ps[i] = pairs[i].p;
        qs[i] = pairs[i].q;
      }
      const HornResult h = HornAlign(ps, qs, weights);
      if (h.valid) next = h.T_target_source;
    }
    const Pose3 step = next * T.Inverse();
    // kVoxelPlanes, kProjective: the cell (pixel) assignment is discontinuous, so near the solution the
    // pose can cycle between a few poses as points change cells or pixels (detail::PoseCycle).
    // kProjective: also a return to within a standard deviation of the pose (its pixels then switch
    // back and forth: the SR-3000 loop-closure pair dithered 0.1–0.4 mm a step for 70 iterations).
    const bool cycled = (m.use_planes || projective) && !far &&
                        (recent.Returns(next, config) ||
                         (projective && recent.ReturnsWithin(next, information, kMaxReturnSqSigmas)));
    recent.Push(T);
    T = next;
    if (median_distance < 0.0) {
      distances.resize(pairs.size());
      for (std::size_t i = 0; i < pairs.size(); ++i) distances[i] = pairs[i].distance;
      median_distance = detail::MedianInPlace(distances);
    }
    o.spread = detail::kMadToSigma * median_distance;
    if (config.adaptive_limit)
      limit = std::clamp(config.adaptive_sigmas * o.spread, std::max(config.min_correspondence_m, config.limit_shrink * limit),
                         limit);
    const double moved = step.translation.norm(), turned = RotationAngleBetween(step, Pose3());
    const bool coarse_settled = moved < 100.0 * config.translation_tolerance_m && turned < 100.0 * config.rotation_tolerance_rad;
    if (far) {  // settled among the centroids: refine on the cells' planes
      if (coarse_settled) far = false;
      continue;
    }
    if (probe && coarse_settled) {
      o.settled = true;
      break;
    }
    // kProjective: also settled once a step lowers χ² by less than kMinChi2Decrease (its pixels
    // then switch at random: the simulated Kinect pair moved 0.02–0.1 mm a step for 20 iterations
    // more, σ ≈ 4 cm over 80 k pairs, before the tolerances stopped it).
    const bool within_noise = step_sq_sigmas < (level > 0 ? detail::kCoarseLevelChi2 : kMinChi2Decrease);
    if ((moved < config.translation_tolerance_m && turned < config.rotation_tolerance_rad) || cycled || within_noise) {
      recent.Clear();
      if (level > 0) {  // settled on a coarse level: go on one level finer (only level 0 settles)
        --level;
        continue;
      }
      if (m.use_planes && !projective && !thin_only) {
        thin_only = true;
        continue;
      }
      o.settled = true;
      break;
    }
  }
  o.T = T;
  return o;
}

// kMadToSigma · median distance of the pairs to the target's surface: along the target normal where
// the pair has one (point to plane, plane to plane, the voxel planes), else the point distance. How far
// apart the surfaces are, independent of how densely the target is sampled: the point distance also
// holds the gap between the target's samples (the gicp LiDAR pair against its raw 69 k-point target:
// 10.6 cm at 0.63 cm from small_gicp's estimate, where the distance along the normal is a few cm).
double SurfaceSpread(const std::vector<Pair>& pairs, bool point_to_point) {
  std::vector<double> d(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Pair& pr = pairs[i];
    d[i] = !point_to_point && pr.n.allFinite() ? std::abs(pr.n.cast<double>().dot(pr.p_world - pr.q))
                                               : pr.distance;
  }
  return detail::kMadToSigma * detail::MedianInPlace(d);
}

// IcpMetric::kPlaneToPlane: gicp.cpp's iterations as an Outcome (the same tests of the result).
Outcome FromGicp(const detail::GicpOutcome& g) {
  Outcome o;
  o.T = g.T;
  o.pairs.reserve(g.pairs.size());
  for (const detail::GicpPair& pr : g.pairs) o.pairs.push_back({pr.p, pr.p_world, pr.q, pr.n, pr.distance});
  o.iterations = g.iterations;
  o.inliers = g.inliers;
  o.active_points = g.active_points;
  o.overlap = g.overlap;
  o.rmse_m = g.rmse_m;
  o.limit_m = g.limit_m;
  o.spread = g.spread;
  o.settled = g.settled;
  o.lost = g.lost;
  return o;
}

// Share of `points` (mapped by T) within `tolerance` of their voxel plane (IcpTargetSearch::kVoxelPlanes'
// match, finest level first): how much of the source lies on the target's surfaces at T.
double FitShare(const detail::VoxelPlanes& planes, const std::vector<Eigen::Vector3d>& points, const Pose3& T,
                double tolerance) {
  std::size_t on = 0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d pw = T * p;
    const detail::PlaneMatch pm = planes.Find(pw);
    if (pm.plane == nullptr) continue;
    const double reach = tolerance + 1.7320508075688772 * pm.cell_m;
    if (std::abs(pm.plane->normal.cast<double>().dot(pw - pm.plane->centroid)) <= tolerance &&
        (pw - pm.plane->centroid).squaredNorm() <= reach * reach)
      ++on;
  }
  return points.empty() ? 0.0 : static_cast<double>(on) / static_cast<double>(points.size());
}

// The unit eigenvector of Σ n nᵀ over the pairs' normals with the largest eigenvalue: the
// direction most of the matched surfaces face (a room's floor and ceiling, or its main walls).
Eigen::Vector3d DominantNormal(const std::vector<Pair>& pairs) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const Pair& pr : pairs)
    if (pr.n.allFinite()) M.noalias() += pr.n.cast<double>() * pr.n.cast<double>().transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
  return es.eigenvectors().col(2);
}

}  // namespace

IcpResult AlignIcp(const PointCloud& source, const PointCloud& target, const Pose3& initial, const IcpConfig& config) {
  Validate(config);
  if (config.target_search == IcpTargetSearch::kAuto && config.metric == IcpMetric::kPointToPlane) {
    // IcpTargetSearch::kAuto: the voxel planes, kept when converged; else the kd-tree from the start.
    IcpConfig planes = config;
    planes.target_search = IcpTargetSearch::kVoxelPlanes;
    planes.max_match_points = config.max_match_points == 0
                                  ? config.auto_plane_points
                                  : std::min(config.max_match_points, config.auto_plane_points);
    IcpResult fast = AlignIcp(source, target, initial, planes);
    if (fast.status == IcpStatus::kConverged) return fast;
    IcpConfig exact = config;
    exact.target_search = IcpTargetSearch::kKdTree;
    return AlignIcp(source, target, initial, exact);
  }
  source.CheckConsistent();
  target.CheckConsistent();
  const bool projective = config.metric == IcpMetric::kPointToPlane && config.target_search == IcpTargetSearch::kProjective;
  CameraFit camera;
  detail::RayTable ray_table;
  if (projective) {
    // IcpTargetSearch::kProjective: the target's camera model, or that model with a per-pixel ray
    // table when the model alone leaves too much (a ToF camera's lens), else the kd-tree search.
    camera = detail::FitTargetCamera(target);
    if (camera.status == CameraFitStatus::kResidualTooLarge) ray_table = detail::BuildRayTable(target, camera);
    if (!camera.ok() && !ray_table.ok) {
      IcpConfig exact = config;
      exact.target_search = IcpTargetSearch::kKdTree;
      return AlignIcp(source, target, initial, exact);
    }
  }
  IcpResult r;
  r.T_target_source = initial;
  r.target_search = projective ? IcpTargetSearch::kProjective
                    : config.metric == IcpMetric::kPointToPlane && config.target_search == IcpTargetSearch::kVoxelPlanes
                        ? IcpTargetSearch::kVoxelPlanes
                        : IcpTargetSearch::kKdTree;
  double voxel = config.source_voxel_m;
  std::vector<Eigen::Vector3d> src;
  if (voxel < 0.0) {
    voxel = AutomaticVoxel(source);
    src = ReduceSource(source, voxel);
    // Dense and noisy frames (a Kinect's 307k points, σ ≈ 5 cm at 5 m) get coarser voxels, so
    // that k neighbours span a patch wide enough for a usable normal (and matching stays cheap).
    for (int grow = 0; grow < 8 && src.size() > config.max_source_points; ++grow) {
      voxel *= 1.5;
      src = ReduceSource(source, voxel);
    }
  } else {
    src = ReduceSource(source, voxel);
  }
  if (config.max_match_points > 0) src = EveryNth(src, config.max_match_points);
  r.source_points = src.size();
  if (src.size() < 6 || !HasValidPoints(target, 6)) {
    r.status = IcpStatus::kTooFewPoints;
    r.reason = "source has " + std::to_string(src.size()) + " and target " + std::to_string(target.CountValid()) +
               " valid points; ICP needs 6 or more in each";
    return r;
  }
  // The target is reduced like the source: partners and normals come from voxel centroids, so
  // normals of noisy far surfaces (a Kinect's wall at 5 m has σ ≈ 5 cm) average over a wider patch.
  const std::vector<Eigen::Vector3d> target_points = ReduceSource(target, voxel);
  Matcher matcher;
  matcher.to_plane = config.metric == IcpMetric::kPointToPlane;
  const double plane_scale = voxel > 0.0 ? voxel : AutomaticVoxel(source);  // kVoxelPlanes' cell unit [m]
  const bool plane_to_plane = config.metric == IcpMetric::kPlaneToPlane;
  std::optional<detail::GicpCloud> gicp_target, gicp_source;
  if (plane_to_plane) {
    gicp_target.emplace(detail::MakeGicpCloud(target_points, config));
    gicp_source.emplace(detail::MakeGicpCloud(src, config));
    auto defined = [](const detail::GicpCloud& c) {
      return std::count_if(c.planes.normals.begin(), c.planes.normals.end(),
                           [](const Eigen::Vector3f& n) { return n.allFinite(); });
    };
    const auto in_target = defined(*gicp_target), in_source = defined(*gicp_source);
    if (in_target < 6 || in_source < 6) {
      r.status = IcpStatus::kDegenerate;
      r.reason = std::to_string(in_source) + " source and " + std::to_string(in_target) +
                 " target points have a plane covariance (their nearest neighbours not collinear); generalized ICP "
                 "needs 6 or more in each: points on a line?";
      return r;
    }
  } else if (matcher.to_plane && (config.target_search == IcpTargetSearch::kVoxelPlanes || projective)) {
    if (!(plane_scale > 0.0)) {
      r.status = IcpStatus::kTooFewPoints;
      r.reason = "the source points all coincide; ICP needs an extent";
      return r;
    }
    BuildPlanes(matcher, target_points, plane_scale, config, target.sensor_pose.translation);
    if (matcher.tree == nullptr) {
      r.status = IcpStatus::kDegenerate;
      r.reason = "only " + std::to_string(matcher.planes->finest().size()) +
                 " cells of the target hold a plane (points on a line, or too sparse for plane_cell_voxels)";
      return r;
    }
    if (projective) matcher.projective.emplace(target, camera, std::move(ray_table), plane_scale, config.normal_neighbors);
  } else {
    matcher.tgt.sensor_pose = target.sensor_pose;
    for (const Eigen::Vector3d& q : target_points) matcher.tgt.points.push_back(q.cast<float>());
    matcher.tgt.width = static_cast<std::uint32_t>(matcher.tgt.points.size());
    matcher.tree = std::make_unique<search::KdTree>(matcher.tgt);
    // Normals of the target: the point-to-plane metric, and the conditioning test of both metrics.
    matcher.normals = EstimateNormals(matcher.tgt, *matcher.tree, config.normal_neighbors);
  }
  const std::vector<Eigen::Vector3d> src_far =
      matcher.use_planes ? EveryNth(src, config.coarse_match_points) : std::vector<Eigen::Vector3d>{};
  auto run = [&](const Pose3& start) {
    return plane_to_plane ? FromGicp(detail::IterateGicp(*gicp_target, *gicp_source, start, config))
                          : Iterate(matcher, src, src_far, start, config);
  };
  Outcome o = run(initial);
  const double misaligned_m = std::max(config.min_correspondence_m, 2.0 * voxel);
  // The status of an outcome; `r` takes the outcome's numbers.
  auto classify = [&](const Outcome& out) {
    r.T_target_source = out.T;
    r.iterations = out.iterations;
    r.inliers = out.inliers;
    r.overlap = out.overlap;
    r.rmse_m = out.rmse_m;
    r.final_limit_m = out.limit_m;
    // Of the last iteration's pairs; on the voxel planes with normals of normal_neighbors' support.
    r.conditioning = out.lost ? 0.0
                              : Conditioning(out.pairs, matcher.use_planes && !projective ? &*matcher.planes : nullptr,
                                             config.normal_neighbors);
    r.reason.clear();
    if (out.lost) {
      r.status = IcpStatus::kNoOverlap;
      r.reason = std::to_string(r.inliers) + " of " + std::to_string(out.active_points) + " source points (" +
                 std::to_string(static_cast<int>(100.0 * r.overlap)) + " %) have a target point within " +
                 std::to_string(r.final_limit_m) + " m; min_overlap needs " +
                 std::to_string(static_cast<int>(100.0 * config.min_overlap)) + " %";
    } else if (r.conditioning < config.degeneracy_ratio) {
      r.status = IcpStatus::kDegenerate;
      r.reason = "the matched surfaces leave a motion unconstrained (conditioning " + std::to_string(r.conditioning) +
                 " < " + std::to_string(config.degeneracy_ratio) + "): e.g. one plane, or points on a line";
    } else if (const double spread = SurfaceSpread(out.pairs, config.metric == IcpMetric::kPointToPoint);
               spread > misaligned_m) {
      // Settled, but the surfaces do not coincide: e.g. a 30° start that turned the room's floor
      // onto a wall (measured: 118° off, 87 % "overlap" within a 0.78 m limit, RMSE 23 cm).
      r.status = IcpStatus::kMisaligned;
      r.reason = "the matched points lie " + std::to_string(spread) +
                 " m from the target's surface (robust spread), more than " + std::to_string(misaligned_m) +
                 " m: the surfaces do not coincide";
    } else if (!out.settled) {
      r.status = IcpStatus::kMaxIterations;
      r.reason = "still moving after " + std::to_string(r.iterations) + " iterations";
    } else {
      r.status = IcpStatus::kConverged;
    }
  };
  classify(o);
  if (r.status == IcpStatus::kConverged && config.symmetry_check) {
    // IcpConfig::symmetry_check: the result turned by ±90° about the dominant normal of its pairs
    // (about their centroid; about the target's centroid too unless both of those found a minimum of
    // their own), re-aligned on the voxel planes (1000 source points, <= 30 iterations).
    // Each pose is scored by the share of those points within misaligned_m of a target plane.
    Matcher own_planes;
    if (!matcher.use_planes && plane_scale > 0.0)
      BuildPlanes(own_planes, target_points, plane_scale, config, target.sensor_pose.translation);
    const Matcher& check = matcher.use_planes ? matcher : own_planes;
    if (check.tree != nullptr) {
      const std::vector<Eigen::Vector3d> probe = EveryNth(src, kSymmetryProbePoints);
      const std::vector<Eigen::Vector3d> probe_far = EveryNth(probe, kSymmetryProbeFarPoints);
      IcpConfig probe_config = config;
      probe_config.max_iterations = std::min<std::size_t>(config.max_iterations, kSymmetryProbeIterations);
      const Eigen::Vector3d axis = DominantNormal(o.pairs);
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const Pair& pr : o.pairs) c += pr.p_world;
      c /= static_cast<double>(o.pairs.size());
      r.fit_share = FitShare(*check.planes, probe, o.T, misaligned_m);
      // About the pairs' centroid, and about the target's (for a box, the turn is about the room's centre).
      Eigen::Vector3d c_target = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& t : target_points) c_target += t;
      c_target /= static_cast<double>(target_points.size());
      Pose3 best;
      int distinct = 0;  // alternatives that settled on a different minimum
      for (int k = 0; k < 4; ++k) {
        if (k == 2 && distinct == 2) break;  // both turns about the pairs' centroid found their own minimum
        const Eigen::Quaterniond q(Eigen::AngleAxisd((k % 2 == 0 ? 0.5 : -0.5) * kIcpPi, axis));
        const Eigen::Vector3d& centre = k < 2 ? c : c_target;
        const Outcome alt = Iterate(check, probe, probe_far, Pose3(q, centre - q * centre) * o.T, probe_config, true);
        // Back at the result, lost, or not settled on the surfaces: no competing pose.
        if (alt.lost || alt.spread > misaligned_m || RotationAngleBetween(alt.T, o.T) < kDistinctRad) continue;
        ++distinct;
        const double share = FitShare(*check.planes, probe, alt.T, misaligned_m);
        if (share > r.alternative_fit_share) {
          r.alternative_fit_share = share;
          best = alt.T;
        }
      }
      if (r.alternative_fit_share > r.fit_share + config.symmetry_margin) {
        // The result was the worse of two minima (measured: a 20° start that settled 90° off in the
        // box-shaped room, share 0.68–0.77 against 0.90–1.00 from the alternative): start again there.
        const double was = r.fit_share, rotated = RotationAngleBetween(best, o.T);
        o = run(best);
        classify(o);
        r.fit_share = FitShare(*check.planes, probe, o.T, misaligned_m);
        r.alternative_fit_share = was;
        if (r.status == IcpStatus::kConverged)
          r.reason = "replaced a minimum " + std::to_string(static_cast<int>(std::lround(rotated * 180.0 / kIcpPi))) +
                     " deg away whose fit share was " + std::to_string(was);
      } else if (distinct > 0 && r.alternative_fit_share >= r.fit_share - config.symmetry_margin) {
        r.status = IcpStatus::kAmbiguous;
        r.reason = "a pose " + std::to_string(static_cast<int>(std::lround(RotationAngleBetween(best, o.T) * 180.0 / kIcpPi))) +
                   " deg away about the dominant normal fits as well (share of the source on the target's planes " +
                   std::to_string(r.alternative_fit_share) + " against " + std::to_string(r.fit_share) +
                   "): a symmetric scene";
      }
    }
  }
  r.converged = r.status == IcpStatus::kConverged;
  return r;
}

}  // namespace facet::registration
