// The cell-level organized grower (facet/segmentation/cell_growing.hpp): cell moments in one
// raster pass, planar cells, growth over the cell graph, coplanar merge, then per-pixel labels.
#include "facet/segmentation/cell_growing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "detail/cell_layout.hpp"
#include "detail/cell_workspace.hpp"
#include "detail/finalize.hpp"
#include "detail/merge.hpp"
#include "detail/neighborhoods.hpp"
#include "detail/region_grower.hpp"

namespace facet {

CellGrowWorkspace::CellGrowWorkspace() : buffers_(std::make_unique<Buffers>()) {}
CellGrowWorkspace::~CellGrowWorkspace() = default;
CellGrowWorkspace::CellGrowWorkspace(CellGrowWorkspace&&) noexcept = default;
CellGrowWorkspace& CellGrowWorkspace::operator=(CellGrowWorkspace&&) noexcept = default;

std::uint32_t AutoCellSize(std::uint32_t width, std::uint32_t height, std::size_t theta) {
  const std::uint32_t shorter = std::min(width, height);
  std::uint32_t s = 8;
  while (s > 2 && (s * 32 > shorter || s * s > theta)) s /= 2;
  return s;
}

namespace detail {
namespace {

// Step 1: float sums per cell and the δ tests between each pixel and its left and upper
// neighbour; labels become 0 (valid) or kInvalidLabel. Returns the number of valid pixels.
std::size_t SumCells(const PointCloud& cloud, const CellLayout& L, float delta_sq, std::vector<RasterSums>& sums,
                     std::vector<std::uint32_t>& labels) {
  sums.assign(L.count(), RasterSums{});
  labels.resize(cloud.size());
  std::size_t valid = 0;
  const Eigen::Vector3f* pts = cloud.points.data();
  for (std::uint32_t v = 0; v < L.height; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * L.width;
    RasterSums* cell_row = sums.data() + static_cast<std::size_t>(v / L.size) * L.cols;
    const bool top_border = v % L.size == 0;
    const bool has_up = v > 0;
    bool left_valid = false;
    for (std::uint32_t cu = 0; cu < L.cols; ++cu) {
      RasterSums& c = cell_row[cu];
      const std::uint32_t u0 = cu * L.size, u1 = std::min(u0 + L.size, L.width);
      // This row's part of the cell in locals (the compiler cannot keep c's floats in registers:
      // they might alias the points).
      Eigen::Vector3f ref = c.ref;
      bool have_ref = c.n != 0.0f;
      float n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
      std::uint32_t inner = 0, jumps = 0, left_pairs = 0, left_near = 0, top_pairs = 0, top_near = 0;
      for (std::uint32_t u = u0; u < u1; ++u) {
        const std::size_t i = row + u;
        const Eigen::Vector3f p = pts[i];
        const bool ok = IsFinitePoint(p);
        labels[i] = ok ? 0u : kInvalidLabel;
        if (!ok) {
          left_valid = false;
          continue;
        }
        if (!have_ref) {
          ref = p;
          have_ref = true;
        }
        const float x = p.x() - ref.x(), y = p.y() - ref.y(), z = p.z() - ref.z();
        n += 1.0f;
        sx += x;
        sy += y;
        sz += z;
        sxx += x * x;
        sxy += x * y;
        sxz += x * z;
        syy += y * y;
        syz += y * z;
        szz += z * z;
        if (left_valid) {
          const bool near = (p - pts[i - 1]).squaredNorm() < delta_sq;
          const bool border = u == u0;
          left_pairs += border;
          left_near += border & near;
          inner += !border;
          jumps += !border & !near;
        }
        if (has_up && labels[i - L.width] != kInvalidLabel) {
          const bool near = (p - pts[i - L.width]).squaredNorm() < delta_sq;
          top_pairs += top_border;
          top_near += top_border & near;
          inner += !top_border;
          jumps += !top_border & !near;
        }
        left_valid = true;
      }
      valid += static_cast<std::size_t>(n);
      c.ref = ref;
      c.n += n;
      c.sx += sx;
      c.sy += sy;
      c.sz += sz;
      c.sxx += sxx;
      c.sxy += sxy;
      c.sxz += sxz;
      c.syy += syy;
      c.syz += syz;
      c.szz += szz;
      c.inner_pairs += inner;
      c.jumps += jumps;
      c.left_pairs = static_cast<std::uint16_t>(c.left_pairs + left_pairs);
      c.left_near = static_cast<std::uint16_t>(c.left_near + left_near);
      c.top_pairs = static_cast<std::uint16_t>(c.top_pairs + top_pairs);
      c.top_near = static_cast<std::uint16_t>(c.top_near + top_near);
    }
  }
  return valid;
}

// Step 2: which cells are planar, and their statistics in double.
void FitCells(const CellLayout& L, const GrowRule& rule, CellGrowWorkspace::Buffers& b) {
  const std::uint32_t n_cells = L.count();
  b.is_planar.assign(n_cells, 0);
  b.planar.resize(n_cells);
  b.flat_order.clear();
  for (std::uint32_t c = 0; c < n_cells; ++c) {
    const RasterSums& s = b.sums[c];
    const std::uint32_t area = (L.U1(c) - L.U0(c)) * (L.V1(c) - L.V0(c));
    // A depth discontinuity: more than 1/8 of the pixel pairs inside the cell are δ apart. Fewer
    // (outliers, or range noise and quantisation near δ, as on far Kinect walls) leave the cell
    // planar but not clean: its pixels are then tested one by one (cell_pixels.cpp).
    if (8 * s.jumps > s.inner_pairs || s.n < 3.0f || 2.0f * s.n < static_cast<float>(area)) continue;
    Eigen::Matrix3d sq;
    sq << s.sxx, s.sxy, s.sxz, s.sxy, s.syy, s.syz, s.sxz, s.syz, s.szz;
    const PlaneAccumulator m = PlaneAccumulator::FromSums(s.ref.cast<double>(), static_cast<std::uint64_t>(s.n),
                                                          Eigen::Vector3d(s.sx, s.sy, s.sz), sq);
    const PlaneFit fit = m.Fit();
    if (!fit.valid) continue;
    const double sigma = rule.noise.Sigma((fit.centroid - rule.sensor).norm());
    const double epsilon = rule.noise_aware ? rule.k_epsilon_sq * sigma * sigma : rule.epsilon;
    if (!(fit.mse < epsilon)) continue;
    PlanarCell& p = b.planar[c];
    p.moments = m;
    p.centroid = fit.centroid;
    p.covariance = m.Covariance();
    p.plane = fit.plane;
    p.mse = fit.mse;
    p.gamma = rule.noise_aware ? rule.k_gamma * sigma : rule.gamma;
    p.sigma_sq = sigma * sigma;
    p.clean = s.jumps == 0;
    b.is_planar[c] = 1;
    b.flat_order.emplace_back(static_cast<float>(fit.mse), c);
  }
  std::sort(b.flat_order.begin(), b.flat_order.end());
}

// δ between cells a and b (4-neighbours): at least half of the valid pixel pairs across their
// shared border, and at least one, closer than δ.
bool Connected(const CellLayout& L, const std::vector<RasterSums>& sums, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
  const RasterSums& s = sums[hi];
  const bool horizontal = hi == lo + 1 && hi % L.cols != 0;
  const unsigned pairs = horizontal ? s.left_pairs : s.top_pairs;
  const unsigned near = horizontal ? s.left_near : s.top_near;
  return near > 0 && 2 * near >= pairs;
}

// Step 3: regions over the cell graph, flattest free planar cell first; returns their moments.
void GrowCells(const CellLayout& L, const GrowRule& rule, std::size_t theta, CellGrowWorkspace::Buffers& b) {
  const std::uint32_t n_cells = L.count();
  b.cell_region.assign(n_cells, 0);
  b.seed_tried.assign(n_cells, 0);
  b.regions.clear();
  auto propose = [&](std::uint32_t q) {
    const std::uint32_t cu = q % L.cols, cv = q / L.cols;
    auto offer = [&](std::uint32_t d) {
      if (!b.is_planar[d] || b.cell_region[d] != 0 || !Connected(L, b.sums, q, d)) return;
      const auto dist_sq = static_cast<float>((b.planar[d].centroid - b.planar[q].centroid).squaredNorm());
      b.heap.push_back({dist_sq, d});
      std::push_heap(b.heap.begin(), b.heap.end());
    };
    if (cu > 0) offer(q - 1);
    if (cu + 1 < L.cols) offer(q + 1);
    if (cv > 0) offer(q - L.cols);
    if (cv + 1 < L.rows) offer(q + L.cols);
  };
  for (const auto& [mse, seed] : b.flat_order) {
    if (b.cell_region[seed] != 0 || b.seed_tried[seed]) continue;
    const auto id = static_cast<std::uint32_t>(b.regions.size() + 1);
    const PlanarCell& s = b.planar[seed];
    CellRegion r{s.moments, s.plane, s.moments.count(), static_cast<double>(s.moments.count()) * s.sigma_sq};
    b.region_cells.assign(1, seed);
    b.cell_region[seed] = id;
    b.heap.clear();
    propose(seed);
    while (!b.heap.empty()) {
      std::pop_heap(b.heap.begin(), b.heap.end());
      const std::uint32_t d = b.heap.back().cell;
      b.heap.pop_back();
      if (b.cell_region[d] != 0) continue;
      const PlanarCell& cell = b.planar[d];
      // γ: RMS distance of the cell's pixels to the region's plane.
      if (!(MeanSquaredDistance(cell.moments, r.plane) < cell.gamma * cell.gamma)) continue;
      // ε: MSE of the union (the current plane's MSE bounds it from above).
      PlaneAccumulator merged = r.moments;
      merged += cell.moments;
      const double n = static_cast<double>(merged.count());
      const double sigma_sq_sum = r.sigma_sq_sum + static_cast<double>(cell.moments.count()) * cell.sigma_sq;
      const double epsilon = rule.noise_aware ? rule.k_epsilon_sq * sigma_sq_sum / n : rule.epsilon;
      if (!(MeanSquaredDistance(merged, r.plane) < epsilon) && !(LowestEigenvalue(merged) < epsilon)) continue;
      r.moments = merged;
      r.sigma_sq_sum = sigma_sq_sum;
      b.cell_region[d] = id;
      b.region_cells.push_back(d);
      if (static_cast<double>(merged.count()) > static_cast<double>(r.fitted_count) * (1.0 + rule.refit_fraction)) {
        const PlaneFit fit = merged.Fit();
        if (fit.valid) r.plane = fit.plane;
        r.fitted_count = merged.count();
      }
      propose(d);
    }
    // Regions far below θ pixels are dropped here (their cells stay free for other regions);
    // the final size test (> θ, after the pixel labels) is Finalize's.
    if (2 * r.moments.count() > theta) {
      b.regions.push_back(r);
    } else {
      for (std::uint32_t c : b.region_cells) {
        b.cell_region[c] = 0;
        b.seed_tried[c] = 1;
      }
    }
  }
}

// After the merge: a region's cell next to another region's cell joins that region when the
// RMS distance of its pixels to that plane is below γ and at most half the RMS distance to its own
// plane (δ-connected cells only; planes fixed during the pass). Growth hands the cells along a
// crease or at the far edge of a surface to whichever region reached them first; this returns
// them, as the pixel grower's boundary refinement does for points. Each move lowers the sum of
// the cells' squared distances to their planes, so the worklist empties. Then the regions'
// moments are summed again from their cells.
void RefineCellRegions(const CellLayout& L, const std::vector<Plane>& planes, CellGrowWorkspace::Buffers& b) {
  auto& region = b.cell_region;
  b.stack.clear();
  for (std::uint32_t c = 0; c < L.count(); ++c)
    if (region[c] != 0) b.stack.push_back(c);
  auto neighbours = [&](std::uint32_t c, auto&& f) {
    const std::uint32_t cu = c % L.cols, cv = c / L.cols;
    if (cu > 0) f(c - 1);
    if (cu + 1 < L.cols) f(c + 1);
    if (cv > 0) f(c - L.cols);
    if (cv + 1 < L.rows) f(c + L.cols);
  };
  while (!b.stack.empty()) {
    const std::uint32_t c = b.stack.back();
    b.stack.pop_back();
    const std::uint32_t a = region[c];
    const PlanarCell& cell = b.planar[c];
    const double own = MeanSquaredDistance(cell.moments, planes[a]);
    double best = own / 4.0;  // clearly nearer (half the RMS distance): noise does not move cells to and fro
    std::uint32_t to = a;
    neighbours(c, [&](std::uint32_t d) {
      const std::uint32_t r = region[d];
      if (r == 0 || r == a || r == to || !Connected(L, b.sums, c, d)) return;
      const double msd = MeanSquaredDistance(cell.moments, planes[r]);
      if (msd < best && msd < cell.gamma * cell.gamma) {
        best = msd;
        to = r;
      }
    });
    if (to == a) continue;
    region[c] = to;
    neighbours(c, [&](std::uint32_t d) {
      if (region[d] == a) b.stack.push_back(d);
    });
  }
  for (auto& m : b.region_moments) m = PlaneAccumulator(m.Centroid());
  for (std::uint32_t c = 0; c < L.count(); ++c)
    if (region[c] != 0) b.region_moments[region[c] - 1] += b.planar[c].moments;
}

// Step 4's candidates: pairs of regions whose cells are 4-neighbours or one cell apart (a row
// or column of non-planar cells along a crease or a thin object between them), sorted, unique.
void AdjacentRegionPairs(const CellLayout& L, const std::vector<std::uint32_t>& cell_region,
                         std::vector<std::uint64_t>& pairs) {
  pairs.clear();
  auto pair = [&](std::uint32_t a, std::uint32_t b) {
    if (a != 0 && b != 0 && a != b) pairs.push_back(std::uint64_t{std::min(a, b)} << 32 | std::max(a, b));
  };
  for (std::uint32_t cv = 0; cv < L.rows; ++cv)
    for (std::uint32_t cu = 0; cu < L.cols; ++cu) {
      const std::uint32_t c = cv * L.cols + cu, a = cell_region[c];
      if (a == 0) continue;
      for (std::uint32_t step = 1; step <= 2; ++step) {
        if (cu + step < L.cols) pair(a, cell_region[c + step]);
        if (cv + step < L.rows) pair(a, cell_region[c + step * L.cols]);
      }
    }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
}

// Step 5b: surfaces too thin or too small to hold a planar cell (a box top seen at a grazing
// angle: a strip a few pixels high) get no seed from the cells. If more than θ valid pixels are
// left unlabelled, the pixel grower (seed 000's algorithm 1, the same RegionGrower) grows over
// them, seeds in raster order; regions of more than θ pixels are added.
void GrowLeftovers(const PointCloud& cloud, const GrowRule& rule, std::size_t theta, std::vector<std::uint32_t>& labels,
                   std::vector<PlaneAccumulator>& moments) {
  std::size_t free = 0;
  for (std::uint32_t l : labels) free += l == 0;
  if (free <= theta) return;
  const CellGrid no_cells;
  RegionGrower grower(cloud.points, labels, rule, no_cells);
  const ImageNeighbors neighbors{cloud.width, cloud.height};
  std::vector<std::uint8_t> tried(labels.size(), 0);
  for (std::uint32_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != 0 || tried[i]) continue;
    if (grower.Grow(i, neighbors) > theta && grower.moments().Fit().valid) {
      moments.push_back(grower.moments());
      const auto id = static_cast<std::uint32_t>(moments.size());
      for (std::uint32_t m : grower.members()) labels[m] = id;
    } else {
      for (std::uint32_t m : grower.members()) tried[m] = 1;
    }
  }
}

}  // namespace
}  // namespace detail

void GrowRegionsCells(const PointCloud& cloud, const GrowConfig& config, CellGrowWorkspace& workspace,
                      SegmentationResult& result) {
  Validate(config);
  if (!cloud.organized()) throw std::invalid_argument("GrowRegionsCells: the cloud is not organized (height 1)");
  cloud.CheckConsistent();
  if (cloud.empty()) {
    result = detail::EmptyResult(cloud, SegmentationStatus::kEmptyCloud);
    return;
  }
  if (cloud.size() >= detail::kCellFlag)
    throw std::invalid_argument("segmentation: clouds of 2^31 points or more are not supported");
  auto& b = workspace.buffers();
  const detail::GrowRule rule = detail::GrowRule::From(config.thresholds, false, detail::SensorOrigin(cloud));
  detail::CellLayout layout;
  layout.width = cloud.width;
  layout.height = cloud.height;
  layout.size = config.grow_cell_size_px != 0 ? config.grow_cell_size_px
                                              : AutoCellSize(cloud.width, cloud.height, config.thresholds.theta);
  layout.cols = (cloud.width + layout.size - 1) / layout.size;
  layout.rows = (cloud.height + layout.size - 1) / layout.size;
  std::vector<std::uint32_t> labels = std::move(result.labels);
  const std::size_t valid = detail::SumCells(cloud, layout, rule.delta_sq, b.sums, labels);
  if (valid == 0 || valid <= config.thresholds.theta) {
    result = detail::EmptyResult(cloud, valid == 0 ? SegmentationStatus::kNoValidPoints
                                                   : SegmentationStatus::kTooFewPoints);
    return;
  }
  detail::FitCells(layout, rule, b);
  detail::GrowCells(layout, rule, config.thresholds.theta, b);
  b.region_moments.clear();
  for (const auto& r : b.regions) b.region_moments.push_back(r.moments);
  if (config.merge_coplanar) {
    // Every pair, as the pixel grower does (parts of a surface cut apart by an object in front),
    // while that is cheap; with more regions (fragmented noisy surfaces) only neighbouring ones.
    constexpr std::size_t kAllPairsUpTo = 128;
    if (b.region_moments.size() <= kAllPairsUpTo) {
      b.pairs.clear();
      for (std::uint32_t a = 1; a <= b.region_moments.size(); ++a)
        for (std::uint32_t c = a + 1; c <= b.region_moments.size(); ++c) b.pairs.push_back(std::uint64_t{a} << 32 | c);
    } else {
      detail::AdjacentRegionPairs(layout, b.cell_region, b.pairs);
    }
    detail::MergeRegionPairs(b.cell_region, b.region_moments, rule, b.pairs);
  }
  std::vector<Plane> planes(b.region_moments.size() + 1);
  for (std::size_t k = 0; k < b.region_moments.size(); ++k) planes[k + 1] = b.region_moments[k].Fit().plane;
  if (config.refine_boundaries) detail::RefineCellRegions(layout, planes, b);
  for (std::size_t k = 0; k < b.region_moments.size(); ++k) {
    planes[k + 1] = b.region_moments[k].Fit().plane;
    b.region_moments[k] = PlaneAccumulator(b.region_moments[k].Centroid());  // refilled from the labels
  }
  detail::LabelCellPixels(cloud, layout, rule, planes, b, labels, b.region_moments);
  detail::GrowLeftovers(cloud, rule, config.thresholds.theta, labels, b.region_moments);
  result = detail::Finalize(cloud, std::move(labels), b.region_moments, {}, config.thresholds.theta);
}

SegmentationResult GrowRegionsCells(const PointCloud& cloud, const GrowConfig& config, CellGrowWorkspace& workspace) {
  SegmentationResult r;
  GrowRegionsCells(cloud, config, workspace, r);
  return r;
}

}  // namespace facet
