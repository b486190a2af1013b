#include "detail/region_grower.hpp"

#include <Eigen/Eigenvalues>
#include <limits>

namespace facet::detail {

GrowRule GrowRule::From(const GrowThresholds& t, bool share, const Eigen::Vector3d& sensor_origin) {
  GrowRule r;
  r.delta_sq = static_cast<float>(t.delta_m * t.delta_m);
  r.epsilon = t.epsilon_m2;
  r.gamma = t.gamma_m;
  r.noise_aware = t.noise_aware;
  r.noise = t.noise;
  r.k_gamma = t.gamma_sigmas;
  r.k_epsilon_sq = t.epsilon_sigmas * t.epsilon_sigmas;
  r.refit_fraction = t.refit_fraction;
  r.share = share;
  r.sensor = sensor_origin;
  return r;
}

RegionGrower::RegionGrower(const std::vector<Eigen::Vector3f>& points, std::vector<std::uint32_t>& labels,
                           const GrowRule& rule, const CellGrid& cells)
    : RegionGrower(points, labels, rule, cells, GrowerBuffers{}) {}

RegionGrower::RegionGrower(const std::vector<Eigen::Vector3f>& points, std::vector<std::uint32_t>& labels,
                           const GrowRule& rule, const CellGrid& cells, GrowerBuffers&& reuse)
    : points_(points),
      labels_(labels),
      rule_(rule),
      cells_(cells),
      state_(std::move(reuse.state)),
      cell_state_(std::move(reuse.cell_state)),
      cell_blocked_(std::move(reuse.cell_blocked)),
      touched_cells_(std::move(reuse.touched_cells)),
      stamp_(reuse.stamp),
      heap_(std::move(reuse.heap)),
      members_(std::move(reuse.members)) {
  // Entries kept from an earlier cloud hold stamps below stamp_: they read as "not this region".
  state_.resize(points.size());
  cell_state_.resize(cells.count());
  cell_blocked_.assign(cells.count(), 0);
  heap_.reserve(4096);
  members_.reserve(4096);
}

GrowerBuffers RegionGrower::Release() {
  return {std::move(state_), std::move(cell_state_), std::move(cell_blocked_), std::move(touched_cells_),
          std::move(heap_),  std::move(members_),    stamp_};
}

void RegionGrower::NextStamp() {
  if (++stamp_ == 0) {  // wrapped: clear once every 2^32 regions
    std::fill(state_.begin(), state_.end(), PointState{});
    std::fill(cell_state_.begin(), cell_state_.end(), CellState{});
    stamp_ = 1;
  }
}

void RegionGrower::ResetRegion() {
  heap_.clear();
  members_.clear();
  touched_cells_.clear();
  have_plane_ = false;
  sq_dist_sum_ = 0.0;
  sigma_sq_sum_ = 0.0;
  next_refit_ = 3;
}

void RegionGrower::Begin(std::uint32_t seed) {
  NextStamp();
  const Eigen::Vector3d p = points_[seed].cast<double>();
  moments_ = PlaneAccumulator(p);  // origin at the seed keeps the sums accurate
  ResetRegion();
  moments_.Add(p);
  sigma_sq_sum_ = rule_.noise_aware ? SigmaSq(p) : 0.0;
  state_[seed] = {stamp_, stamp_};
  members_.push_back(seed);
  if (cells_.enabled()) MarkTried(cells_.CellOf(seed));
}

bool RegionGrower::TryAdd(std::uint32_t j) {
  const Eigen::Vector3d p = points_[j].cast<double>();
  const double n = static_cast<double>(moments_.count());
  const double s2 = rule_.noise_aware ? SigmaSq(p) : 0.0;
  double dist_sq = 0.0;
  if (have_plane_) {
    const double dist = plane_.SignedDistance(p);
    dist_sq = dist * dist;
    // γ test against the current plane (seed 000: distance of p' to the optimal plane).
    const double gamma = rule_.noise_aware ? rule_.k_gamma * std::sqrt(s2) : rule_.gamma;
    if (!(dist_sq < gamma * gamma)) return false;
    // ε test: the mean squared distance to any plane bounds the optimal plane's MSE from above,
    // so the O(1) bound decides whenever it is below ε; otherwise solve exactly.
    const double epsilon =
        rule_.noise_aware ? rule_.k_epsilon_sq * (sigma_sq_sum_ + s2) / (n + 1.0) : rule_.epsilon;
    const double bound = (sq_dist_sum_ + dist_sq) / (n + 1.0);
    if (!(bound < epsilon) && !(moments_.MseWith(p) < epsilon)) return false;
  }
  moments_.Add(p);
  sq_dist_sum_ += dist_sq;
  sigma_sq_sum_ += s2;
  if (moments_.count() >= next_refit_) Refit();
  return true;
}

std::uint64_t RegionGrower::TryAddCell(std::uint32_t c, std::uint32_t entry) {
  const Cell& cell = cells_.Get(c);
  if (!have_plane_) {  // the region's first cell
    Merge(cell.moments, 0.0, cell.sigma_sq_sum);
    return cell.inliers;
  }
  // Every inlier p has |n·p + d| <= |n·c + d| + max_residual + sinθ·radius, θ the angle between the
  // region's and the cell's normals: when that is below γ, all pass the γ test.
  const Eigen::Vector3d& n = plane_.normal;
  const double offset = plane_.SignedDistance(cell.centroid);
  const double cos_t = std::min(1.0, std::abs(n.dot(cell.normal)));
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  const double worst = std::abs(offset) + cell.max_residual + sin_t * cell.radius;
  const double gamma = rule_.noise_aware ? rule_.k_gamma * rule_.noise.Sigma(cell.min_range) : rule_.gamma;
  if (!(worst < gamma)) return TryAddCellPointwise(c, entry);
  // Σ over the cell of the squared distances to the current plane, from its moments.
  const double nc = static_cast<double>(cell.moments.count());
  const double cell_sq_dist = nc * (n.dot(cell.covariance * n) + offset * offset);
  const double total = static_cast<double>(moments_.count()) + nc;
  const double epsilon =
      rule_.noise_aware ? rule_.k_epsilon_sq * (sigma_sq_sum_ + cell.sigma_sq_sum) / total : rule_.epsilon;
  if (!((sq_dist_sum_ + cell_sq_dist) / total < epsilon)) {
    PlaneAccumulator merged = moments_;
    merged += cell.moments;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(merged.Covariance(), Eigen::EigenvaluesOnly);
    if (!(es.eigenvalues()(0) < epsilon)) return TryAddCellPointwise(c, entry);
  }
  Merge(cell.moments, cell_sq_dist, cell.sigma_sq_sum);
  return cell.inliers;
}

// The bound failed: test each inlier (γ against the current plane), keep those δ-connected to an
// earlier kept one (raster order: one connected set), require the set to touch the region.
std::uint64_t RegionGrower::TryAddCellPointwise(std::uint32_t c, std::uint32_t entry) {
  const Cell& cell = cells_.Get(c);
  const double gamma = rule_.noise_aware ? rule_.k_gamma * rule_.noise.Sigma(cell.min_range) : rule_.gamma;
  const double gamma_sq = gamma * gamma;
  const std::uint32_t s = cells_.size();
  std::uint64_t mask = 0;
  PlaneAccumulator sub(cell.centroid);
  double sq_dist = 0.0;
  cells_.ForEachPixel(c, [&](std::uint32_t i, std::uint32_t bit) {
    if (!cells_.IsInlier(c, bit)) return;
    const Eigen::Vector3f& p = points_[i];
    const double d = plane_.SignedDistance(p.cast<double>());
    if (!(d * d < gamma_sq)) return;
    if (mask != 0) {
      const std::uint32_t bu = bit % s, bv = bit / s;
      bool linked = false;
      auto link = [&](bool inside, std::uint32_t nbit, std::uint32_t q) {
        if (!linked && inside && ((mask >> nbit) & 1u) && (points_[q] - p).squaredNorm() < rule_.delta_sq)
          linked = true;
      };
      link(bu > 0, bit - 1, i - 1);
      if (bv > 0) {
        const std::uint32_t up = i - cells_.width();
        link(bu > 0, bit - s - 1, up - 1);
        link(true, bit - s, up);
        link(bu + 1 < s, bit - s + 1, up + 1);
      }
      if (!linked) return;
    }
    mask |= std::uint64_t{1} << bit;
    sub.Add(p.cast<double>());
    sq_dist += d * d;
  });
  if (mask == 0) return 0;
  bool touches = false;
  if (entry != CellGrid::kNoCell) {
    touches = (mask >> cells_.BitOf(entry)) & 1u;
  } else {
    cells_.ForEachBorderPixel(c, [&](std::uint32_t b) {
      if (touches || !((mask >> cells_.BitOf(b)) & 1u)) return;
      cells_.ForEachImageNeighbor(b, [&](std::uint32_t q) {
        if (!touches && state_[q].member == stamp_ &&
            (points_[q] - points_[b]).squaredNorm() < rule_.delta_sq)
          touches = true;
      });
    });
  }
  if (!touches) return 0;
  const double nc = static_cast<double>(sub.count());
  const double total = static_cast<double>(moments_.count()) + nc;
  const double sigma_sq =
      rule_.noise_aware ? cell.sigma_sq_sum * nc / static_cast<double>(cell.moments.count()) : 0.0;
  const double epsilon =
      rule_.noise_aware ? rule_.k_epsilon_sq * (sigma_sq_sum_ + sigma_sq) / total : rule_.epsilon;
  if (!((sq_dist_sum_ + sq_dist) / total < epsilon)) {
    PlaneAccumulator merged = moments_;
    merged += sub;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(merged.Covariance(), Eigen::EigenvaluesOnly);
    if (!(es.eigenvalues()(0) < epsilon)) return 0;
  }
  Merge(sub, sq_dist, sigma_sq);
  return mask;
}

void RegionGrower::Merge(const PlaneAccumulator& moments, double sq_dist, double sigma_sq) {
  moments_ += moments;
  sq_dist_sum_ += sq_dist;
  sigma_sq_sum_ += sigma_sq;
  if (moments_.count() >= next_refit_) Refit();
}

void RegionGrower::Refit() {
  const PlaneFit fit = moments_.Fit();
  const std::size_t n = moments_.count();
  const auto step = static_cast<std::size_t>(rule_.refit_fraction * static_cast<double>(n));
  next_refit_ = n + std::max<std::size_t>(1, step);
  if (!fit.valid) return;  // collinear start: keep accepting on δ until a plane is defined
  plane_ = fit.plane;
  have_plane_ = true;
  sq_dist_sum_ = fit.mse * static_cast<double>(n);  // the new plane is optimal for the members
}

}  // namespace facet::detail
