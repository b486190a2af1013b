#pragma once
// Closed-form eigenvalues of a symmetric 3×3 matrix (Smith 1961, "Eigenvalues of a symmetric 3 × 3
// matrix", CACM 4(4); the trigonometric solution of the characteristic cubic, as discussed by Kopp
// 2008, "Efficient numerical diagonalization of hermitian 3 × 3 matrices") and the unit eigenvector of
// one eigenvalue from the cross products of the rows of A − λI. For the scale selection's iterations
// (eq. 18/20 need the plane's normal and the collinearity test at every k); the features at the chosen
// k still come from PlaneAccumulator::Fit (Eigen's solver).
//
// Accuracy (tested against Eigen's iterative SelfAdjointEigenSolver): the matrix is scaled by its
// largest entry and shifted by its mean eigenvalue, so an eigenvalue's absolute error is a few ulps of
// ‖A‖ where the eigenvalues are apart; near a double root the cubic's root is ill-conditioned and the
// error grows to about √eps · ‖A‖ (the same as Eigen's computeDirect, PlaneAccumulator::Fit's comment).
// The eigenvector's angular error is about eps · ‖A‖ / gap (gap: distance to the nearest other
// eigenvalue); when the gap is ~0 any unit vector of the eigenspace is an answer.
#include <Eigen/Core>

namespace facet::classify::detail {

/// A symmetric 3×3 matrix by its upper triangle.
struct Symmetric3 {
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
};

/// The eigenvalues, ascending. NaN entries give NaN eigenvalues.
Eigen::Vector3d SymmetricEigenvalues(const Symmetric3& a);

/// A unit eigenvector of `a` for its eigenvalue `lambda` (one of SymmetricEigenvalues(a)): the
/// longest cross product of two rows of a − λI; when a − λI is numerically of rank 1 (λ within about
/// 16 √eps · ‖a‖ of another eigenvalue) the vector of least Rayleigh quotient orthogonal to its
/// longest row. a = λI (every vector is one) and NaN input give (1, 0, 0).
Eigen::Vector3d SymmetricEigenvector(const Symmetric3& a, double lambda);

}  // namespace facet::classify::detail
