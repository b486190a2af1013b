// The cell-level organized grower (facet/segmentation/cell_growing.hpp): cell moments in one
// raster pass, planar cells, growth over the cell graph, coplanar merge, then per-pixel labels.
#include "facet/segmentation/cell_growing.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "detail/cell_layout.hpp"
#include "detail/cell_raster.hpp"
#include "detail/cell_size.hpp"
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

// The planarity of moments as PlaneAccumulator::Fit decides it (valid, mse), from the eigenvalues
// alone: computeDirect yields the same eigenvalues with or without eigenvectors, so `valid` and
// `mse` are Fit's bits. The plane (the eigenvector) is needed only for a seed (CellPlane).
struct Planarity {
  bool valid = false;
  double mse = 0.0;
};
Planarity PlanarityOf(const PlaneAccumulator& m, const Eigen::Matrix3d& covariance) {
  Planarity p;
  if (m.count() < 3) return p;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(covariance, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d lambda = es.eigenvalues().cwiseMax(0.0);
  const double total = lambda.sum();
  p.valid = lambda(1) > 1e-7 * std::max(total, 1e-300);  // Fit's collinearity test
  p.mse = lambda(0);
  return p;
}

// Sorts keys (mse bits << 32 | cell, appended in ascending cell order) ascending: a stable LSD
// radix sort over the four bytes of the mse bits (the cells stay ascending within equal mse, as
// std::sort of the (mse, cell) pairs orders them); a byte that all keys share is skipped.
void SortFlatOrder(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& scratch) {
  const std::size_t n = keys.size();
  std::uint32_t count[4][256] = {};
  for (std::uint64_t k : keys)
    for (int d = 0; d < 4; ++d) ++count[d][(k >> (32 + 8 * d)) & 0xFFu];
  scratch.resize(n);
  for (int d = 0; d < 4; ++d) {
    std::uint32_t* c = count[d];
    if (c[(keys.empty() ? 0 : keys[0] >> (32 + 8 * d)) & 0xFFu] == n) continue;
    for (std::uint32_t total = 0, b = 0; b < 256; ++b) {
      const std::uint32_t here = c[b];
      c[b] = total;
      total += here;
    }
    for (std::uint64_t k : keys) scratch[c[(k >> (32 + 8 * d)) & 0xFFu]++] = k;
    keys.swap(scratch);
  }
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
    const PlaneAccumulator m = PlaneAccumulator::FromSums(
        s.ref.cast<double>(), static_cast<std::uint64_t>(s.n), Eigen::Vector3d(s.sx, s.sy, s.sz), sq);
    const Eigen::Matrix3d covariance = m.Covariance();
    const Planarity fit = PlanarityOf(m, covariance);
    if (!fit.valid) continue;
    const Eigen::Vector3d centroid = m.Centroid();
    const double sigma = rule.noise.Sigma((centroid - rule.sensor).norm());
    const double epsilon = rule.noise_aware ? rule.k_epsilon_sq * sigma * sigma : rule.epsilon;
    if (!(fit.mse < epsilon)) continue;
    PlanarCell& p = b.planar[c];
    p.moments = m;
    p.centroid = centroid;
    p.covariance = covariance;
    p.mse = fit.mse;
    p.gamma = rule.noise_aware ? rule.k_gamma * sigma : rule.gamma;
    p.sigma_sq = sigma * sigma;
    p.clean = s.jumps == 0;
    b.is_planar[c] = 1;
    // + 0: a −0 mse orders as +0, as the float comparison of std::sort did (mse >= 0, not NaN).
    const float key = static_cast<float>(fit.mse) + 0.0f;
    b.flat_order.push_back(std::uint64_t{std::bit_cast<std::uint32_t>(key)} << 32 | c);
  }
  SortFlatOrder(b.flat_order, b.flat_scratch);
}

// MeanSquaredDistance (merge.hpp) of a planar cell, from its stored centroid and covariance: the
// same operations on the same values as Centroid() and Covariance() would give.
double CellMeanSquaredDistance(const PlanarCell& cell, const Plane& plane) {
  const double offset = plane.SignedDistance(cell.centroid);
  return plane.normal.dot(cell.covariance * plane.normal) + offset * offset;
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
  for (const std::uint64_t key : b.flat_order) {
    const auto seed = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
    if (b.cell_region[seed] != 0 || b.seed_tried[seed]) continue;
    const auto id = static_cast<std::uint32_t>(b.regions.size() + 1);
    const PlanarCell& s = b.planar[seed];
    CellRegion r{s.moments, s.moments.Fit().plane, s.moments.count(),
                 static_cast<double>(s.moments.count()) * s.sigma_sq};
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
      if (!(CellMeanSquaredDistance(cell, r.plane) < cell.gamma * cell.gamma)) continue;
      // ε: MSE of the union (the current plane's MSE bounds it from above).
      PlaneAccumulator merged = r.moments;
      merged += cell.moments;
      const double n = static_cast<double>(merged.count());
      const double sigma_sq_sum = r.sigma_sq_sum + static_cast<double>(cell.moments.count()) * cell.sigma_sq;
      const double epsilon = rule.noise_aware ? rule.k_epsilon_sq * sigma_sq_sum / n : rule.epsilon;
      if (!(MeanSquaredDistance(merged, r.plane) < epsilon) && !(LowestEigenvalue(merged) < epsilon))
        continue;
      r.moments = merged;
      r.sigma_sq_sum = sigma_sq_sum;
      b.cell_region[d] = id;
      b.region_cells.push_back(d);
      if (static_cast<double>(merged.count()) >
          static_cast<double>(r.fitted_count) * (1.0 + rule.refit_fraction)) {
        const PlaneFit fit = merged.Fit();
        if (fit.valid) r.plane = fit.plane;
        r.fitted_count = merged.count();
      }
      propose(d);
    }
    // Regions far below θ pixels are dropped here (their cells stay free for other regions);
    // the final size test (> θ, after the pixel labels) is Finalize's. A region of one cell is
    // kept only when that cell is clean: a lone cell with δ jumps inside is no evidence of a plane
    // (on noisy far walls such one-cell fragments took the pixels of the walls around them; with
    // s² ≤ θ/2, as 4 px cells at θ = 100, one cell is below the size test anyway).
    if (2 * r.moments.count() > theta && (b.region_cells.size() > 1 || s.clean)) {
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
    const double own = CellMeanSquaredDistance(cell, planes[a]);
    double best = own / 4.0;  // clearly nearer (half the RMS distance): noise does not move cells to and fro
    std::uint32_t to = a;
    neighbours(c, [&](std::uint32_t d) {
      const std::uint32_t r = region[d];
      if (r == 0 || r == a || r == to || !Connected(L, b.sums, c, d)) return;
      const double msd = CellMeanSquaredDistance(cell, planes[r]);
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

// Step 4's candidates, from the cell graph alone: every cell of no region goes to the region
// whose cells reach it first in a breadth-first flood over the 4-connected cell graph (its
// nearest region in cell steps, ties to the lower cell index); two regions are neighbours when
// their zones touch. The zones partition the grid, so the neighbours form a planar graph (at most
// 3R − 6 edges for R regions). Candidates are the neighbours (a crease, a row of non-planar cells
// or a small object between two parts of a surface) and the pairs with a common neighbour (a
// surface cut apart by an object in front that has a region of its own, as a box on a table):
// at most E + Σ deg²/2 pairs, sorted and unique.
void ZoneAdjacentRegionPairs(const CellLayout& L, const std::vector<std::uint32_t>& cell_region,
                             std::vector<std::uint32_t>& zone, std::vector<std::uint32_t>& queue,
                             std::vector<std::uint32_t>& stamp, std::vector<std::uint32_t>& list,
                             std::vector<std::uint64_t>& pairs) {
  zone = cell_region;
  queue.clear();
  for (std::uint32_t c = 0; c < L.count(); ++c)
    if (zone[c] != 0) queue.push_back(c);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t c = queue[head], cu = c % L.cols, cv = c / L.cols;
    auto reach = [&](std::uint32_t d) {
      if (zone[d] != 0) return;
      zone[d] = zone[c];
      queue.push_back(d);
    };
    if (cu > 0) reach(c - 1);
    if (cu + 1 < L.cols) reach(c + 1);
    if (cv > 0) reach(c - L.cols);
    if (cv + 1 < L.rows) reach(c + L.cols);
  }
  pairs.clear();
  auto pair = [&](std::uint32_t a, std::uint32_t b) {
    if (a != 0 && b != 0 && a != b) pairs.push_back(std::uint64_t{std::min(a, b)} << 32 | std::max(a, b));
  };
  for (std::uint32_t c = 0; c < L.count(); ++c) {
    if (c % L.cols + 1 < L.cols) pair(zone[c], zone[c + 1]);
    if (c / L.cols + 1 < L.rows) pair(zone[c], zone[c + L.cols]);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  // Pairs two steps apart: the neighbour lists (CSR over `queue`, in `zone`'s storage: the zones
  // are no longer needed), then every two neighbours of a region.
  std::uint32_t regions = 0;
  for (std::uint64_t p : pairs) regions = std::max(regions, static_cast<std::uint32_t>(p & 0xFFFFFFFFu));
  auto& offset = zone;
  offset.assign(regions + 2, 0);
  for (std::uint64_t p : pairs) ++offset[(p >> 32) + 1], ++offset[(p & 0xFFFFFFFFu) + 1];
  for (std::uint32_t r = 1; r < offset.size(); ++r) offset[r] += offset[r - 1];
  queue.assign(offset.back(), 0);
  for (std::uint64_t p : pairs) {
    const auto a = static_cast<std::uint32_t>(p >> 32), b = static_cast<std::uint32_t>(p & 0xFFFFFFFFu);
    queue[offset[a]++] = b;
    queue[offset[b]++] = a;
  }
  for (std::uint32_t r = regions + 1; r > 0; --r) offset[r] = offset[r - 1];  // back to the starts
  offset[0] = 0;
  // Region by region (a ascending): its neighbours b > a and its neighbours' neighbours b > a,
  // each once (a stamp per region), sorted: the same sorted unique list as sorting every pair.
  pairs.clear();  // the zone-adjacent pairs are in the neighbour lists now
  stamp.assign(regions + 1, 0);
  for (std::uint32_t a = 1; a <= regions; ++a) {
    list.clear();
    auto take = [&](std::uint32_t b) {
      if (b <= a || stamp[b] == a) return;
      stamp[b] = a;
      list.push_back(b);
    };
    for (std::uint32_t i = offset[a]; i < offset[a + 1]; ++i) {
      const std::uint32_t r = queue[i];
      take(r);
      for (std::uint32_t j = offset[r]; j < offset[r + 1]; ++j) take(queue[j]);
    }
    std::sort(list.begin(), list.end());
    for (std::uint32_t b : list) pairs.push_back(std::uint64_t{a} << 32 | b);
  }
}

// The merge candidates of the leftover grower's regions (ids > cell_regions), which step 6 grows
// after step 4's merge (a part of a surface the cells missed: the floor between a table's legs):
// a leftover region and any region before it, when the smaller one's pixels lie within γ (RMS,
// at its centroid) of the larger one's plane: step 3's test for a cell joining a region, on the
// parts (γ at the part's centroid in noise-aware mode). Without it the ε test alone joins parallel
// surfaces side by side that one tilted plane threads (ε = 10⁻³ m² is 3 cm RMS: two horizontal
// faces 15 cm apart in height on the simulated laser room). The merge then applies its ε rules.
void LeftoverMergePairs(const GrowRule& rule, std::uint32_t cell_regions, CellGrowWorkspace::Buffers& b) {
  const auto& moments = b.region_moments;
  const auto regions = static_cast<std::uint32_t>(moments.size());
  auto& planes = b.planes;  // the cell regions' planes of step 5 are there already
  planes.resize(regions + 1);
  for (std::uint32_t k = cell_regions + 1; k <= regions; ++k) planes[k] = moments[k - 1].Fit().plane;
  b.pairs.clear();
  for (std::uint32_t l = cell_regions + 1; l <= regions; ++l)
    for (std::uint32_t a = 1; a < l; ++a) {
      const bool l_smaller = moments[l - 1].count() <= moments[a - 1].count();
      const PlaneAccumulator& part = l_smaller ? moments[l - 1] : moments[a - 1];
      const Plane& plane = planes[l_smaller ? a : l];
      const double gamma =
          rule.noise_aware ? rule.k_gamma * rule.noise.Sigma((part.Centroid() - rule.sensor).norm()) : rule.gamma;
      if (MeanSquaredDistance(part, plane) < gamma * gamma) b.pairs.push_back(std::uint64_t{a} << 32 | l);
    }
  std::sort(b.pairs.begin(), b.pairs.end());
}

}  // namespace
}  // namespace detail

void GrowRegionsCells(const PointCloud& cloud, const GrowConfig& config, CellGrowWorkspace& workspace,
                      SegmentationResult& result) {
  Validate(config);
  if (!cloud.organized())
    throw std::invalid_argument("GrowRegionsCells: the cloud is not organized (height 1)");
  cloud.CheckConsistent();
  if (cloud.empty()) {
    result = detail::EmptyResult(cloud, SegmentationStatus::kEmptyCloud);
    return;
  }
  if (cloud.size() >= detail::kCellFlag)
    throw std::invalid_argument("segmentation: clouds of 2^31 points or more are not supported");
  auto& b = workspace.buffers();
  const detail::GrowRule rule = detail::GrowRule::From(config.thresholds, false, detail::SensorOrigin(cloud));
  const std::size_t theta = config.thresholds.theta;
  detail::CellLayout layout = detail::CellLayout::Of(
      cloud.width, cloud.height,
      config.grow_cell_size_px != 0 ? config.grow_cell_size_px : AutoCellSize(cloud.width, cloud.height, theta));
  std::vector<std::uint32_t> labels = std::move(result.labels);
  const std::size_t valid = detail::SumCells(cloud, layout, rule.delta_sq, b, labels);
  // The side from the frame (detail/cell_size.hpp): twice AutoCellSize's where the image still has
  // enough cells of it and its δ jumps lie along curves (edges), not scattered over its surfaces;
  // the 2s sums are added up from the s sums (no second pass over the image).
  if (config.grow_cell_size_px == 0 && detail::MayDoubleCellSide(cloud.width, cloud.height, theta, layout.size) &&
      detail::CleanSharesAllowDoubling(detail::CountCleanCells(layout, b.sums))) {
    b.coarse_sums.reserve(b.sums.size());  // both buffers keep the fine grid's capacity across the swap
    detail::CoarsenCells(layout, b.sums, b.coarse_sums);
    b.sums.swap(b.coarse_sums);
    layout = detail::CellLayout::Of(cloud.width, cloud.height, 2 * layout.size);
  }
  if (valid == 0 || valid <= theta) {
    result = detail::EmptyResult(
        cloud, valid == 0 ? SegmentationStatus::kNoValidPoints : SegmentationStatus::kTooFewPoints);
    return;
  }
  detail::FitCells(layout, rule, b);
  detail::GrowCells(layout, rule, theta, b);
  b.region_moments.clear();
  for (const auto& r : b.regions) b.region_moments.push_back(r.moments);
  if (config.merge_coplanar) {
    detail::ZoneAdjacentRegionPairs(layout, b.cell_region, b.zone, b.stack, b.zone_stamp, b.zone_list,
                                    b.pairs);
    detail::MergeRegionPairs(b.cell_region, b.region_moments, rule, b.pairs, b.merge);
  }
  auto& planes = b.planes;
  planes.resize(b.region_moments.size() + 1);
  for (std::size_t k = 0; k < b.region_moments.size(); ++k) planes[k + 1] = b.region_moments[k].Fit().plane;
  if (config.refine_boundaries) detail::RefineCellRegions(layout, planes, b);
  for (std::size_t k = 0; k < b.region_moments.size(); ++k) {
    planes[k + 1] = b.region_moments[k].Fit().plane;
    b.region_moments[k] = PlaneAccumulator(b.region_moments[k].Centroid());  // refilled from the labels
  }
  detail::LabelCellPixels(cloud, layout, rule, planes, b, labels, b.region_moments);
  std::size_t labelled = 0;  // each labelled pixel once (LabelCellPixels' moments)
  for (const auto& m : b.region_moments) labelled += m.count();
  const auto cell_regions = static_cast<std::uint32_t>(b.region_moments.size());
  bool merged = false;
  detail::GrowLeftovers(cloud, rule, theta, valid - labelled, labels, b);
  if (config.merge_coplanar && b.region_moments.size() > cell_regions) {
    detail::LeftoverMergePairs(rule, cell_regions, b);
    // The merge relabels a list of the region ids, not the pixels; Finalize reads the pixels'
    // labels through it (one pass over the image instead of two).
    b.label_regions.resize(b.region_moments.size());
    for (std::uint32_t k = 0; k < b.label_regions.size(); ++k) b.label_regions[k] = k + 1;
    detail::MergeRegionPairs(b.label_regions, b.region_moments, rule, b.pairs, b.merge);
    merged = b.region_moments.size() < b.label_regions.size();
  }
  result.shared.clear();
  detail::Finalize(cloud, std::move(labels), b.region_moments, std::move(result.shared),
                   theta, b.finalize, result, merged ? &b.label_regions : nullptr);
}

SegmentationResult GrowRegionsCells(const PointCloud& cloud, const GrowConfig& config,
                                    CellGrowWorkspace& workspace) {
  SegmentationResult r;
  GrowRegionsCells(cloud, config, workspace, r);
  return r;
}

}  // namespace facet
