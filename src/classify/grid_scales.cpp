// The fast path of scale selection (eq. 18/20) and of the fixed-radius neighbourhoods: moments
// from multi-resolution voxel grids (see grid_scales.hpp for the approximations).
#include "facet/classify/grid_scales.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "detail/moment_grid.hpp"
#include "facet/core/plane_accumulator.hpp"
#include "facet/search/radix_sort.hpp"
#include "facet/core/validate.hpp"

namespace facet::classify {
namespace {

using detail::MomentGrid;
using detail::Moments;

constexpr double kHalfWidthPerRadius = 0.88622692545275801;  // √π / 2: square and disc of equal area
/// [m] the cell size whose cube of `block` cells per side holds the neighbourhood of radius r, and back.
double CellOfRadius(double r, int block) { return 2.0 * kHalfWidthPerRadius * r / block; }
double RadiusOfCell(double cell, int block) { return cell * block / (2.0 * kHalfWidthPerRadius); }
constexpr double kGridCurvatureFloor = 1e-9;                  // [1/m], as the exact path's floor
/// Most adaptive levels: max_radius_m <= 1000 min_radius_m gives at most 2 log2(1000) + 1 = 20.
constexpr std::size_t kMaxLevels = 21;

/// The valid points relative to the lower corner of their bounds, and their extent.
struct RelativeCloud {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points;
  std::vector<std::int64_t> index_of;  ///< per cloud point: index into points, −1 if invalid
  double extent = 0.0;                 ///< [m] largest side of the bounds
};

RelativeCloud Relative(const PointCloud& cloud) {
  RelativeCloud r;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.IsValid(i)) {
      lo = lo.cwiseMin(cloud.points[i].cast<double>());
      hi = hi.cwiseMax(cloud.points[i].cast<double>());
    }
  if (lo.x() <= hi.x()) {
    r.origin = lo;
    r.extent = (hi - lo).maxCoeff();
  }
  r.index_of.assign(cloud.size(), -1);
  r.points.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.IsValid(i)) {
      r.index_of[i] = static_cast<std::int64_t>(r.points.size());
      r.points.push_back(cloud.points[i].cast<double>() - r.origin);
    }
  return r;
}

void CheckCell(const RelativeCloud& rc, double cell_m) {
  if (rc.extent / cell_m >= detail::kMaxCellIndex)
    throw std::invalid_argument("grid scales: the cloud's extent " + std::to_string(rc.extent) +
                                " m is too large for a grid cell of " + std::to_string(cell_m) + " m");
}

/// The status, eigenvalues and normal (not yet oriented) of a neighbourhood of `n` points with
/// covariance `cov`: PlaneAccumulator::Fit's collinearity rule (SpansAPlane), one closed-form
/// 3×3 solve (computeDirect).
PointScale FitCovariance(double n, const Eigen::Matrix3d& cov, double radius_m, std::uint32_t k_min) {
  PointScale s;
  s.k = static_cast<std::uint32_t>(std::lround(std::max(n, 0.0)));
  s.radius_m = static_cast<float>(radius_m);
  s.iterations = 1;
  if (n < static_cast<double>(k_min) || n < 3.0) {
    s.status = ScaleStatus::kTooFewNeighbors;
    return s;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(0.0);
  const double h = kHalfWidthPerRadius * radius_m;
  if (!(ev.sum() > 1e-12 * h * h)) {
    s.status = ScaleStatus::kDuplicates;
    return s;
  }
  s.eigenvalues = ev;
  const bool planar = SpansAPlane(ev);
  s.status = planar ? ScaleStatus::kConverged : ScaleStatus::kCollinear;
  if (planar) s.normal = es.eigenvectors().col(0).normalized().cast<float>();
  return s;
}

PointScale FromMoments(const Moments& m, double radius_m, std::uint32_t k_min) {
  return FitCovariance(m.n, m.Covariance(), radius_m, k_min);
}

/// The adaptive levels: half-widths h0·√2^j, j = 0..L−1, two chains of doublings.
std::vector<MomentGrid> BuildLevels(const RelativeCloud& rc, const GridScaleConfig& g) {
  const double h0 = CellOfRadius(g.min_radius_m, g.cells_per_side);
  CheckCell(rc, h0);
  const std::size_t count = std::min(
      kMaxLevels, static_cast<std::size_t>(std::floor(2.0 * std::log2(g.max_radius_m / g.min_radius_m))) + 1);
  std::vector<MomentGrid> levels;
  levels.reserve(count);
  levels.emplace_back(rc.points, h0);
  if (count > 1) levels.emplace_back(rc.points, h0 * std::numbers::sqrt2);
  while (levels.size() < count) levels.push_back(levels[levels.size() - 2].Coarsened());
  return levels;
}

/// What the iteration needs of one cube: its count, mean and covariance (xx xy xz yy yz zz).
struct Cube {
  double n = 0.0;
  double log_n = 0.0;  ///< log(max(n, 1e-3)), for the nearest-count search
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 1> cov = decltype(cov)::Zero();
  std::uint32_t fit = 0xFFFFFFFFu;  ///< index of its fit (CubeCache::Fit), none yet
  Eigen::Matrix3d Covariance() const {
    Eigen::Matrix3d c;
    c << cov(0), cov(1), cov(2), cov(1), cov(3), cov(4), cov(2), cov(4), cov(5);
    return c;
  }
  double Trace() const { return cov(0) + cov(3) + cov(5); }
};

/// Every level's cubes, computed once per distinct cube (a cube depends only on the level's
/// BlockKey of the query position) and shared by all query positions on it: the results are
/// the same as computing each cube afresh. Flat open-addressing tables, grown by doubling.
class CubeCache {
 public:
  CubeCache(const std::vector<MomentGrid>& levels, int block) : levels_(levels), block_(block), tables_(levels.size()) {}
  std::size_t size() const { return levels_.size(); }
  double Radius(std::size_t j) const { return RadiusOfCell(levels_[j].cell(), block_); }
  /// Index of the cube of level j around q (into Get(j, ·)).
  std::uint32_t Find(std::size_t j, const Eigen::Vector3d& q) {
    Table& t = tables_[j];
    const MomentGrid& level = levels_[j];
    const auto corner = level.BlockCorner(q, block_);
    const std::uint64_t key = MomentGrid::BlockKeyOfCorner(corner, block_);
    if (2 * (t.cubes.size() + 1) > t.slots.size()) {
      // Slots grow by doubling from 256: sizing them once for the level's cells cost fewer
      // instructions (0.965 G against 1.018 G on Oakland ac) but more CPU time (the fill, page faults).
      if (t.cubes.empty()) t.cubes.reserve(level.cells());  // usually enough: no regrowth
      Grow(t, 2 * t.slots.size());
    }
    const std::size_t mask = t.slots.size() - 1;
    std::size_t s = Slot(key) & mask;
    for (; t.slots[s].index != kEmpty; s = (s + 1) & mask)
      if (t.slots[s].key == key) return t.slots[s].index;
    // Query positions come in share-cell key order, so the block's columns (x, y) are often
    // those of the level's last new cube (another z): found once, reused (the same sums).
    if (t.columns.rows < 0 || t.columns.x0 != corner[0] || t.columns.y0 != corner[1])
      level.FindColumns(corner[0], corner[1], block_, t.columns);
    const Moments m = level.SumColumns(t.columns, corner[2], block_);
    Cube c;
    c.n = m.n;
    c.log_n = std::log(std::max(m.n, 1e-3));
    if (m.n > 0) {
      c.mean = m.Mean();
      const Eigen::Matrix3d cov = m.Covariance();
      c.cov << cov(0, 0), cov(0, 1), cov(0, 2), cov(1, 1), cov(1, 2), cov(2, 2);
    }
    t.slots[s] = {key, static_cast<std::uint32_t>(t.cubes.size())};
    t.cubes.push_back(c);
    return t.slots[s].index;
  }
  const Cube& Get(std::size_t j, std::uint32_t i) const { return tables_[j].cubes[i]; }
  /// The cube's FitCovariance at the level's radius (k_min 3), computed on first use.
  const PointScale& Fit(std::size_t j, std::uint32_t i) {
    Cube& c = tables_[j].cubes[i];
    if (c.fit == kEmpty) {
      c.fit = static_cast<std::uint32_t>(fits_.size());
      fits_.push_back(FitCovariance(c.n, c.Covariance(), Radius(j), 3));
    }
    return fits_[c.fit];
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  struct Entry {  ///< one slot of the open-addressing table: key and index side by side
    std::uint64_t key = 0;
    std::uint32_t index = kEmpty;
  };
  struct Table {
    std::vector<Entry> slots;
    std::vector<Cube> cubes;
    detail::BlockColumns columns;  ///< of the last new cube
  };
  static std::size_t Slot(std::uint64_t key) { return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 24); }
  static void Grow(Table& t, std::size_t size) {  // size: a power of two (at least 256)
    std::vector<Entry> slots(std::max<std::size_t>(256, size));
    const std::size_t mask = slots.size() - 1;
    for (const Entry& e : t.slots)
      if (e.index != kEmpty) {
        std::size_t d = Slot(e.key) & mask;
        while (slots[d].index != kEmpty) d = (d + 1) & mask;
        slots[d] = e;
      }
    t.slots.swap(slots);
  }
  const std::vector<MomentGrid>& levels_;
  int block_;
  std::vector<Table> tables_;
  std::vector<PointScale> fits_;
};

/// One query position's cubes per level, looked up on first use.
class LevelMoments {
 public:
  LevelMoments(CubeCache& cache, const Eigen::Vector3d& q) : cache_(cache), q_(q) { index_.fill(kNone); }
  std::size_t size() const { return cache_.size(); }
  const Cube& At(std::size_t j) { return cache_.Get(j, IndexAt(j)); }
  const PointScale& FitAt(std::size_t j) { return cache_.Fit(j, IndexAt(j)); }
  double Radius(std::size_t j) const { return cache_.Radius(j); }
  /// Count within radius r [m]: linear between levels, ∝ r² (surface) beyond the ends.
  double CountAt(double r) {
    const double x = 2.0 * std::log2(r / Radius(0));
    if (!(x > 0)) return At(0).n * (r / Radius(0)) * (r / Radius(0));
    const std::size_t top = size() - 1;
    if (x >= static_cast<double>(top)) return At(top).n * (r / Radius(top)) * (r / Radius(top));
    const auto a = static_cast<std::size_t>(x);
    const double t = x - static_cast<double>(a);
    return (1.0 - t) * At(a).n + t * At(a + 1).n;
  }
  /// The level whose count is nearest `target` (in ratio), searched from `j`: up to the first
  /// level with at least `target` (counts grow with the level), then the nearer of it and the
  /// one below.
  std::size_t Nearest(double target, std::size_t j) {
    while (j + 1 < size() && At(j).n < target) ++j;
    while (j > 0 && At(j - 1).n >= target) --j;
    const double log_target = std::log(target);
    if (j > 0 && At(j - 1).n > 0 && std::abs(At(j - 1).log_n - log_target) < std::abs(At(j).log_n - log_target))
      --j;
    return j;
  }

 private:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::uint32_t IndexAt(std::size_t j) {
    if (index_[j] == kNone) index_[j] = cache_.Find(j, q_);
    return index_[j];
  }
  CubeCache& cache_;
  Eigen::Vector3d q_;
  std::array<std::uint32_t, kMaxLevels> index_{};
};

/// Eq. 18/20 on the levels at relative position q (sensor noise σ at q's range).
PointScale AdaptiveAt(CubeCache& cache, const Eigen::Vector3d& q, double sigma, const ScaleSelectionConfig& c) {
  LevelMoments lm(cache, q);
  const std::size_t top = lm.size() - 1;
  if (lm.At(top).n < static_cast<double>(c.k_min)) {
    PointScale s;
    s.status = ScaleStatus::kTooFewNeighbors;
    s.k = static_cast<std::uint32_t>(std::lround(lm.At(top).n));
    return s;
  }
  const double k_lo = c.k_min, k_hi = c.k_threshold;
  double k = c.k0;
  std::size_t j = lm.Nearest(k, lm.size() / 3);
  ScaleStatus status = ScaleStatus::kMaxIterations;
  std::uint32_t iterations = 0;
  PointScale s;
  for (std::uint32_t it = 0; it < c.max_count; ++it) {
    iterations = it + 1;
    s = lm.FitAt(j);
    if (s.status != ScaleStatus::kConverged) break;
    const Cube& m = lm.At(j);
    const double r = lm.Radius(j);
    const double rho = m.n / (std::numbers::pi * r * r);
    const double d = std::abs(s.normal.cast<double>().dot(q - m.mean));
    const double mu2 = (8.0 / 9.0) * (m.Trace() + (m.mean - q).squaredNorm());
    const double kappa = std::max(2.0 * d / mu2, kGridCurvatureFloor);  // κ = 2d/μ² (§3.1.4 c)
    const double r_star = OptimalRadius(c.d1, c.d2, c.epsilon, sigma, rho, kappa);  // eq. 18
    const double k_next = std::clamp(c.gamma * lm.CountAt(r_star) + (1.0 - c.gamma) * k, k_lo, k_hi);  // eq. 20
    const std::size_t next = lm.Nearest(k_next, j);
    if (next == j) {
      status = ScaleStatus::kConverged;
      break;
    }
    k = k_next;
    j = next;
  }
  if (s.status == ScaleStatus::kConverged && status == ScaleStatus::kMaxIterations)
    s = lm.FitAt(j);  // the last update, not yet evaluated
  if (s.status == ScaleStatus::kConverged) s.status = status;
  s.iterations = iterations;
  return s;
}

/// The share cells of the valid points: per point its cell (cells numbered in key order, so
/// neighbouring cells are near in memory) and per cell the centroid of its points.
struct ShareCells {
  std::vector<std::uint32_t> cell_of;        ///< per relative point
  std::vector<Eigen::Vector3d> centroid;     ///< per cell
};

ShareCells MakeShareCells(const RelativeCloud& rc, double cell_m) {
  CheckCell(rc, cell_m);
  std::vector<std::uint64_t> keys(rc.points.size());
  std::vector<std::uint32_t> order(rc.points.size());
  for (std::size_t i = 0; i < rc.points.size(); ++i) {
    keys[i] = detail::PackedCell(rc.points[i], 1.0 / cell_m);
    order[i] = static_cast<std::uint32_t>(i);
  }
  search::StableSortByKey(keys, order);
  ShareCells sc;
  sc.cell_of.resize(rc.points.size());
  std::vector<double> counts;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (i == 0 || keys[i] != keys[i - 1]) {
      sc.centroid.emplace_back(Eigen::Vector3d::Zero());
      counts.push_back(0.0);
    }
    sc.centroid.back() += rc.points[order[i]];
    counts.back() += 1.0;
    sc.cell_of[order[i]] = static_cast<std::uint32_t>(sc.centroid.size() - 1);
  }
  for (std::size_t c = 0; c < counts.size(); ++c) sc.centroid[c] /= counts[c];
  return sc;
}

/// Runs `compute(position, PointScale* one_per_result)` once per share cell (or per query) and
/// fills `out` (one result per scale), orienting normals towards the sensor per point. Share
/// cells are computed in their key order (spatially coherent), each once.
template <typename Compute>
void ForEachShared(const PointCloud& cloud, const RelativeCloud& rc, const std::vector<std::size_t>& queries,
                   const GridScaleConfig& g, std::vector<ScaleSelectionResult>& out, Compute compute) {
  const std::size_t scales = out.size();
  for (auto& r : out) r.points.assign(queries.size(), PointScale{});
  for (std::size_t i : queries)
    if (i >= cloud.size()) throw std::invalid_argument("grid scales: query index out of range");
  const Eigen::Vector3d sensor = cloud.sensor_pose.translation - rc.origin;
  const auto emit = [&](std::size_t qi, const Eigen::Vector3d& p, const PointScale* computed) {
    for (std::size_t s = 0; s < scales; ++s) {
      PointScale& ps = out[s].points[qi];
      ps = computed[s];
      if (ps.status == ScaleStatus::kConverged || ps.status == ScaleStatus::kMaxIterations)
        if (ps.normal.cast<double>().dot(sensor - p) < 0.0) ps.normal = -ps.normal;
    }
  };
  if (g.share_cell_m > 0) {
    const ShareCells share = MakeShareCells(rc, g.share_cell_m);
    constexpr std::uint32_t kUnused = 0xFFFFFFFFu;
    std::vector<std::uint32_t> slot_of(share.centroid.size(), kUnused);  // share cell → cached scales
    for (std::size_t i : queries)
      if (rc.index_of[i] >= 0) slot_of[share.cell_of[static_cast<std::size_t>(rc.index_of[i])]] = 0;
    std::vector<PointScale> cache;
    for (std::size_t cell = 0; cell < slot_of.size(); ++cell)
      if (slot_of[cell] != kUnused) {
        slot_of[cell] = static_cast<std::uint32_t>(cache.size());
        cache.resize(cache.size() + scales);
        compute(share.centroid[cell], &cache[cache.size() - scales]);
      }
    for (std::size_t qi = 0; qi < queries.size(); ++qi) {
      const std::int64_t i = rc.index_of[queries[qi]];
      if (i < 0) continue;  // kInvalidPoint
      const Eigen::Vector3d& p = rc.points[static_cast<std::size_t>(i)];
      emit(qi, p, &cache[slot_of[share.cell_of[static_cast<std::size_t>(i)]]]);
    }
  } else {
    std::vector<PointScale> fresh(scales);
    for (std::size_t qi = 0; qi < queries.size(); ++qi) {
      const std::int64_t i = rc.index_of[queries[qi]];
      if (i < 0) continue;  // kInvalidPoint
      const Eigen::Vector3d& p = rc.points[static_cast<std::size_t>(i)];
      compute(p, fresh.data());
      emit(qi, p, fresh.data());
    }
  }
  for (auto& r : out)
    for (const PointScale& s : r.points) {
      if (s.status == ScaleStatus::kConverged) ++r.converged;
      if (!HasEigenvalues(s.status)) ++r.degenerate;
    }
}

}  // namespace

void Validate(const GridScaleConfig& g) {
  RequireConfig("GridScaleConfig", g.share_cell_m >= 0 && std::isfinite(g.share_cell_m), "share_cell_m",
                g.share_cell_m, ">= 0");
  RequireConfig("GridScaleConfig", g.min_radius_m > 0 && std::isfinite(g.min_radius_m), "min_radius_m",
                g.min_radius_m, "> 0");
  RequireConfig("GridScaleConfig", g.max_radius_m > g.min_radius_m && g.max_radius_m <= 1000 * g.min_radius_m,
                "max_radius_m", g.max_radius_m, "> min_radius_m and <= 1000 min_radius_m");
  RequireConfig("GridScaleConfig", g.cells_per_side >= 2 && g.cells_per_side <= 8, "cells_per_side",
                g.cells_per_side, "in [2, 8]");
}

ScaleSelectionResult GridSelectScales(const PointCloud& cloud, const std::vector<std::size_t>& queries,
                                      const ScaleSelectionConfig& selection, const GridScaleConfig& grid) {
  Validate(selection);
  Validate(grid);
  const RelativeCloud rc = Relative(cloud);
  std::vector<ScaleSelectionResult> out(1);
  const std::vector<MomentGrid> levels = BuildLevels(rc, grid);
  CubeCache cache(levels, grid.cells_per_side);
  const Eigen::Vector3d sensor = cloud.sensor_pose.translation - rc.origin;
  ForEachShared(cloud, rc, queries, grid, out, [&](const Eigen::Vector3d& q, PointScale* scale) {
    const double range = selection.assumed_range_m > 0 ? selection.assumed_range_m : (q - sensor).norm();
    *scale = AdaptiveAt(cache, q, NoiseSigma(selection.noise, range), selection);
  });
  return std::move(out[0]);
}

std::vector<ScaleSelectionResult> GridMultiRadiusScales(const PointCloud& cloud,
                                                        const std::vector<std::size_t>& queries,
                                                        const std::vector<double>& radii_m,
                                                        const FixedScaleConfig& fixed,
                                                        const GridScaleConfig& grid) {
  if (radii_m.empty()) throw std::invalid_argument("GridMultiRadiusScales: no radius");
  for (double r : radii_m) {
    FixedScaleConfig c = fixed;
    c.radius_m = r;
    Validate(c);
  }
  Validate(grid);
  const RelativeCloud rc = Relative(cloud);
  std::vector<MomentGrid> grids;
  if (!rc.points.empty())
    for (double r : radii_m) {
      CheckCell(rc, CellOfRadius(r, grid.cells_per_side));
      grids.emplace_back(rc.points, CellOfRadius(r, grid.cells_per_side));
    }
  std::vector<ScaleSelectionResult> out(radii_m.size());
  ForEachShared(cloud, rc, queries, grid, out, [&](const Eigen::Vector3d& q, PointScale* scales) {
    for (std::size_t j = 0; j < grids.size(); ++j) scales[j] = FromMoments(grids[j].BoxAround(q, grid.cells_per_side), radii_m[j], fixed.k_min);
  });
  return out;
}

}  // namespace facet::classify
