#pragma once
/// \file First and second moments of a point set, updated in O(1) per point (seed 000 §IV), and
/// the optimal plane they define: the eigenvector of the smallest eigenvalue of the covariance.
///
/// Sums are kept relative to an `origin` in double precision, so clouds far from the origin (UTM
/// coordinates) keep their accuracy when the origin is set near the data. Accumulators merge by
/// addition (`+=`), also across different origins.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>

#include "facet/core/plane.hpp"

namespace facet {

/// Result of fitting a plane to accumulated moments.
struct PlaneFit {
  Plane plane;                                        ///< optimal plane through the centroid
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(); ///< [m]
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero(); ///< ascending λ1 ≤ λ2 ≤ λ3 of the covariance [m²]
  Eigen::Matrix3d eigenvectors = Eigen::Matrix3d::Identity(); ///< columns match eigenvalues
  double mse = 0.0;        ///< mean squared point-to-plane distance [m²] (= λ1)
  double curvature = 0.0;  ///< surface variation λ1 / (λ1+λ2+λ3) [-]
  bool valid = false;      ///< false with fewer than 3 points or a degenerate (collinear) set
};

/// Whether a point set with covariance eigenvalues `eigenvalues` [m²] (ascending, clamped at 0)
/// spans a plane: λ2 > 1e-7 · max(λ1 + λ2 + λ3, 1e-300). Collinear or coincident points leave the
/// plane undetermined (λ2 ≈ 0). Eigen's closed-form solver (`computeDirect`) is accurate only to
/// about √eps·λ3 near a double root (exactly collinear points give λ2 ≈ 4e-9·λ3), hence the
/// relative threshold 1e-7: a strip of aspect 1 : 3000 or thinner counts as a line. NaN eigenvalues
/// give false. The one rule of PlaneAccumulator::Fit and of the classify module's scale selections.
inline bool SpansAPlane(const Eigen::Vector3d& eigenvalues) {
  return eigenvalues(1) > 1e-7 * std::max(eigenvalues.sum(), 1e-300);
}

class PlaneAccumulator {
 public:
  explicit PlaneAccumulator(const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) : origin_(origin) {}

  void Add(const Eigen::Vector3d& p) {  // inline: the innermost call of every segmentation
    const Eigen::Vector3d q = p - origin_;
    ++count_;
    sum_ += q;
    sum_sq_.noalias() += q * q.transpose();
  }
  void Remove(const Eigen::Vector3d& p) {  ///< inverse of Add for a point that was added
    if (count_ == 0) return;
    const Eigen::Vector3d q = p - origin_;
    --count_;
    sum_ -= q;
    sum_sq_.noalias() -= q * q.transpose();
  }
  /// The accumulator of `count` points whose sums about `origin` were gathered elsewhere:
  /// sum = Σ (p − origin), sum_sq = Σ (p − origin)(p − origin)ᵀ.
  static PlaneAccumulator FromSums(const Eigen::Vector3d& origin, std::uint64_t count, const Eigen::Vector3d& sum,
                                   const Eigen::Matrix3d& sum_sq) {
    PlaneAccumulator a(origin);
    a.count_ = count;
    a.sum_ = sum;
    a.sum_sq_ = sum_sq;
    return a;
  }
  PlaneAccumulator& operator+=(const PlaneAccumulator& other);
  void Clear();

  std::uint64_t count() const { return count_; }
  const Eigen::Vector3d& origin() const { return origin_; }
  Eigen::Vector3d Centroid() const;      ///< undefined (NaN) when empty
  Eigen::Matrix3d Covariance() const;    ///< population covariance [m²]
  /// MSE the set would have with p added, without changing the accumulator.
  double MseWith(const Eigen::Vector3d& p) const;
  PlaneFit Fit() const;

 private:
  Eigen::Vector3d origin_;
  std::uint64_t count_ = 0;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();     ///< Σ (p − origin)
  Eigen::Matrix3d sum_sq_ = Eigen::Matrix3d::Zero();  ///< Σ (p − origin)(p − origin)ᵀ
};

}  // namespace facet
