#include "facet/search/neighbor_table.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "detail/neighborhoods.hpp"

namespace facet::detail {

double LowestEigenvalue(const PlaneAccumulator& moments) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(moments.Covariance(), Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(0));
}

namespace {
// PlaneAccumulator::Covariance: sum_sq / n − mean·meanᵀ with mean = sum / n, entry by entry.
Eigen::Matrix3d LocalCovariance(const LocalMoments& m) {
  double s[3], ss[6];
  m.Sums(s, ss);
  const auto n = static_cast<double>(m.count());
  const double mx = s[0] / n, my = s[1] / n, mz = s[2] / n;
  Eigen::Matrix3d c;
  c(0, 0) = ss[0] / n - mx * mx;
  c(1, 1) = ss[1] / n - my * my;
  c(2, 2) = ss[2] / n - mz * mz;
  c(0, 1) = c(1, 0) = ss[3] / n - mx * my;
  c(1, 2) = c(2, 1) = ss[4] / n - my * mz;
  c(0, 2) = c(2, 0) = ss[5] / n - mx * mz;
  return c;
}
}  // namespace

double LowestEigenvalue(const LocalMoments& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(LocalCovariance(m), Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(0));
}

double LowestEigenvalueLowerBound(const LocalMoments& m) {
  // For eigenvalues 0 <= λ1 <= λ2 <= λ3: det = λ1·λ2·λ3 and m2 = λ1λ2 + λ1λ3 + λ2λ3 >= λ2·λ3, so
  // λ1 >= det / m2 (tight when λ1 << λ2: a flat neighbourhood, relative gap about λ1/λ2). Formed
  // on D = n²·C = n·Σqqᵀ − Σq·Σqᵀ (no division per entry): λ1(C) >= det(D) / (m2(D)·n²). The
  // slack covers rounding: D's entries against C's (a few ε of n·Σq_a² each; the origin is the
  // point itself, within δ of its neighbours, so that is a few ε·n²·s with s the largest |c_ab|),
  // det's six triple products (≤ 64 ε s_D³, s_D the largest |d_ab|), m2's minors (≤ 64 ε s_D²,
  // added to the divisor), and computeDirect's own error on λ1: a few ε·s, up to a few √ε·s
  // (√ε ≈ 1.5·10⁻⁸) when λ1 ≈ λ2 (the cubic's double root, where its angle is ill-conditioned),
  // for which 10⁻⁷·s is left (there det / m2 is also ≈ λ1 / 3 below λ1). Not positive: 0. Flat
  // neighbourhoods have λ1 >> 10⁻⁷·s unless they are noise-free to 10⁻⁴ of their extent.
  double sum[3], sq[6];
  m.Sums(sum, sq);
  const auto n = static_cast<double>(m.count());
  const double dxx = n * sq[0] - sum[0] * sum[0], dyy = n * sq[1] - sum[1] * sum[1];
  const double dzz = n * sq[2] - sum[2] * sum[2], dxy = n * sq[3] - sum[0] * sum[1];
  const double dyz = n * sq[4] - sum[1] * sum[2], dxz = n * sq[5] - sum[0] * sum[2];
  const double s =
      std::max({std::abs(dxx), std::abs(dyy), std::abs(dzz), std::abs(dxy), std::abs(dyz), std::abs(dxz)});
  const double minor_xy = dxx * dyy - dxy * dxy;
  const double minor_xz = dxx * dzz - dxz * dxz;
  const double minor_yz = dyy * dzz - dyz * dyz;
  const double det = dxx * minor_yz - dxy * (dxy * dzz - dyz * dxz) + dxz * (dxy * dyz - dyy * dxz);
  constexpr double kRounding = 64.0 * std::numeric_limits<double>::epsilon();
  const double det_low = det - kRounding * s * s * s;
  const double m2_high = minor_xy + minor_xz + minor_yz + kRounding * s * s;
  const double trace = dxx + dyy + dzz;
  if (!(det_low > 0.0) || !(m2_high > 0.0) || !(trace > 0.0)) return 0.0;
  const double bound = (det_low / m2_high - 1e-7 * s) / (n * n);
  return std::isfinite(bound) && bound > 0.0 ? bound : 0.0;
}

std::vector<std::uint32_t> NeighborTable(const PointCloud& cloud, std::size_t k, float radius) {
  static_assert(kNoNeighbor == search::kNoNeighbor);
  if (std::isfinite(radius)) {  // the sorted voxel grid: the same sets as the kd-tree
    search::NeighborTableConfig config;
    config.k = k;
    config.radius_m = radius;
    return search::KNearestWithinRadius(cloud, config).neighbors;
  }
  return search::KNearestWithinRadiusKdTree(cloud, k, radius).neighbors;
}

}  // namespace facet::detail
