#include "detail/symmetric_eigen3.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace facet::classify::detail {

Eigen::Vector3d SymmetricEigenvalues(const Symmetric3& a) {
  // Scale by the largest entry (no overflow or underflow in the cubes below), then shift by the
  // mean eigenvalue q = tr/3: B = (A − qI)/p with p² = ‖A − qI‖²_F / 6 has eigenvalues 2 cos θ,
  // det(B)/2 = cos 3θ (Smith 1961).
  const double s = std::max(
      {std::abs(a.xx), std::abs(a.xy), std::abs(a.xz), std::abs(a.yy), std::abs(a.yz), std::abs(a.zz)});
  if (!(s > 0.0)) return Eigen::Vector3d::Constant(s == 0.0 ? 0.0 : s);  // zero matrix, or NaN
  const double inv = 1.0 / s;
  const double xx = a.xx * inv, xy = a.xy * inv, xz = a.xz * inv, yy = a.yy * inv, yz = a.yz * inv,
               zz = a.zz * inv;
  const double q = (xx + yy + zz) / 3.0;
  const double bx = xx - q, by = yy - q, bz = zz - q;
  const double off = xy * xy + xz * xz + yz * yz;
  const double p2 = (bx * bx + by * by + bz * bz + 2.0 * off) / 6.0;
  if (!(p2 > 0.0)) return Eigen::Vector3d::Constant(q * s);  // a multiple of I
  const double p = std::sqrt(p2);
  // det(A − qI) / (2 p³), clamped: rounding can push it just outside [−1, 1] near a double root.
  const double det = bx * (by * bz - yz * yz) - xy * (xy * bz - yz * xz) + xz * (xy * yz - by * xz);
  const double r = std::clamp(det / (2.0 * p2 * p), -1.0, 1.0);
  const double theta = std::acos(r) / 3.0;  // in [0, π/3]
  const double c = std::cos(theta), sn = std::sin(theta);
  // 2 cos θ >= 2 cos(θ + 2π/3) ... with cos(θ ± 2π/3) = −c/2 ∓ (√3/2) sin θ.
  const double largest = q + 2.0 * p * c;
  const double smallest = q - p * (c + std::numbers::sqrt3 * sn);
  const double middle = 3.0 * q - largest - smallest;  // the trace
  return Eigen::Vector3d(smallest, std::clamp(middle, smallest, largest), largest) * s;
}

Eigen::Vector3d SymmetricEigenvector(const Symmetric3& a, double lambda) {
  const Eigen::Vector3d r0(a.xx - lambda, a.xy, a.xz);
  const Eigen::Vector3d r1(a.xy, a.yy - lambda, a.yz);
  const Eigen::Vector3d r2(a.xz, a.yz, a.zz - lambda);
  const double l0 = r0.squaredNorm(), l1 = r1.squaredNorm(), l2 = r2.squaredNorm();
  const double rows = std::max({l0, l1, l2});
  if (!(rows > 1e-140 && rows < 1e140)) {
    // Far from 1 the products of squared lengths below under- or overflow: solve a − λI scaled by its
    // largest entry (rare; covariances in m² are near 1e-4).
    const double s = std::max({r0.cwiseAbs().maxCoeff(), r1.cwiseAbs().maxCoeff(), r2.cwiseAbs().maxCoeff()});
    if (!(s > 0.0) || !std::isfinite(s)) return Eigen::Vector3d::UnitX();  // a = λI, or NaN / ∞
    const double inv = 1.0 / s;
    return SymmetricEigenvector(
        {r0.x() * inv, r0.y() * inv, r0.z() * inv, r1.y() * inv, r1.z() * inv, r2.z() * inv}, 0.0);
  }
  // Each cross product of two rows is orthogonal to the row space, so it spans the null space
  // when the rank is 2; the longest is the best conditioned. Its length is about
  // (λ2 − λ1)(λ3 − λ1) against rounding noise of eps·‖A‖²: below kRankTwo·‖A‖² the direction is
  // noise (λ is within about √eps·‖A‖ of a double root), and a vector orthogonal to the longest row
  // (the other eigenvalue's direction) is taken instead, which is off the eigenspace by at most
  // that gap.
  constexpr double kRankTwo = 16.0 * 1.4901161193847656e-08;  // 16 √eps
  const Eigen::Vector3d c01 = r0.cross(r1), c02 = r0.cross(r2), c12 = r1.cross(r2);
  const double n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
  const double noise = kRankTwo * kRankTwo * rows * rows;
  if (n01 >= n02 && n01 >= n12 && n01 > noise) return c01 / std::sqrt(n01);
  if (n02 >= n12 && n02 > noise) return c02 / std::sqrt(n02);
  if (n12 > noise) return c12 / std::sqrt(n12);
  // Rank 1 or 0 (a double eigenvalue): the eigenspace is about the plane orthogonal to the longest
  // row; the vector of that plane with the smallest Rayleigh quotient (a 2×2 eigen problem,
  // tan 2θ = 2b / (a − c)) is the eigenvector of the smaller of the two close eigenvalues.
  const Eigen::Vector3d& row = l0 >= l1 && l0 >= l2 ? r0 : (l1 >= l2 ? r1 : r2);
  const Eigen::Vector3d axis =
      std::abs(row.x()) <= std::abs(row.y()) && std::abs(row.x()) <= std::abs(row.z())
          ? Eigen::Vector3d::UnitX()
          : (std::abs(row.y()) <= std::abs(row.z()) ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d e1 = row.cross(axis).normalized(), e2 = row.normalized().cross(e1);
  // B = A − λI restricted to the plane: Bᵀ = B, so eᵢᵀ B eⱼ = (B eᵢ)·eⱼ with B eᵢ = (r0·eᵢ, r1·eᵢ, r2·eᵢ).
  const Eigen::Vector3d b1(r0.dot(e1), r1.dot(e1), r2.dot(e1)), b2(r0.dot(e2), r1.dot(e2), r2.dot(e2));
  const double theta = 0.5 * std::atan2(2.0 * b1.dot(e2), b1.dot(e1) - b2.dot(e2));  // the larger one's
  return (-std::sin(theta) * e1 + std::cos(theta) * e2).normalized();
}

}  // namespace facet::classify::detail
