#pragma once
/// \file Ring simplification by Douglas–Peucker, and the validity-preserving variant used for
/// outlines: simplify every ring of a polygon; when the result is not valid (a shortcut crossed
/// another edge), retry with half the tolerance, down to the unsimplified polygon.
#include "facet/polygon/polygon2d.hpp"

namespace facet::polygon {

/// Douglas–Peucker on a closed ring: keeps the two vertices farthest apart along the ring's
/// bounding diagonal as anchors, then recursively every vertex farther than `tolerance_m` from
/// the chord of its piece. Returns at least 3 vertices when the input has them.
Ring2 SimplifyRing(const Ring2& ring, double tolerance_m);
/// The same, as the ascending indices of the kept vertices.
std::vector<std::size_t> SimplifyRingIndices(const Ring2& ring, double tolerance_m);
std::vector<std::size_t> SimplifyRingIndices(std::span<const Eigen::Vector2d> ring, double tolerance_m);

/// Instruction set of FarthestFromChord. kAuto and kAvx: AVX where the CPU has it (checked at run
/// time), else scalar; kScalar forces the scalar loop. Both give the same bits: each lane's
/// arithmetic is the scalar one (no fused multiply-add), only the order of the comparisons differs,
/// and ties go to the lowest index. (Baseline SSE2, two vertices per step, was measured slower
/// than the scalar loop: +2.5 % instructions on the bench frames; docs/polygons.md.)
enum class ChordIsa { kAuto, kScalar, kAvx };

/// Douglas–Peucker's step on piece (i, j) of a closed ring (i < j <= n; j == n stands for vertex 0):
/// the interior vertex i < k < j farthest from the chord segment ring[i]–ring[j mod n].
struct FarthestVertex {
  std::size_t index = 0;  ///< the farthest vertex, the first on ties; i when none is interior
  double d2 = -1.0;       ///< its squared distance to the segment (m²); −1 when none is interior
};
/// The squared distance is to the nearest point of the segment: to ring[i] where the projection
/// falls before it (or the chord is a point), to ring[j] where it falls after it, else to the line.
/// Throws std::invalid_argument naming j when j > ring.size(); j <= i + 1 has no interior vertex.
FarthestVertex FarthestFromChord(std::span<const Eigen::Vector2d> ring, std::size_t i, std::size_t j,
                                 ChordIsa isa = ChordIsa::kAuto);

/// Douglas–Peucker on one closed ring at non-increasing tolerances: Indices(τ) returns exactly
/// SimplifyRingIndices(ring, τ). Each piece's farthest vertex does not depend on τ, so the
/// recursion at a smaller τ refines the one at a larger τ: a call continues from the pieces the
/// previous call left unsplit instead of starting over (a larger τ than the previous one starts
/// over). Views `ring`, which must outlive the simplifier.
class RingSimplifier {
 public:
  explicit RingSimplifier(std::span<const Eigen::Vector2d> ring);
  std::vector<std::size_t> Indices(double tolerance_m);
  /// Splits the piece that starts at ring vertex `first` (a kept vertex of the last Indices call)
  /// at its farthest vertex, as Douglas–Peucker would at a smaller τ; the next Indices call (at a
  /// τ no larger) keeps that vertex and splits the two halves further while they exceed τ. False
  /// when no unsplit piece starts there (the edge joins two consecutive ring vertices). Used to
  /// undo a shortcut that crosses another edge without lowering τ for the whole ring.
  bool Split(std::size_t first);

 private:
  struct Piece {
    std::size_t first = 0, last = 0;  ///< ring indices; last may be n (vertex 0)
    std::size_t worst_k = 0;          ///< the farthest interior vertex from the chord
    double worst_d2 = -1.0;           ///< its squared distance to the chord segment
  };
  void Start();
  void Push(std::size_t first, std::size_t last, std::vector<Piece>& to) const;

  std::span<const Eigen::Vector2d> ring_;
  ChordIsa isa_ = ChordIsa::kAuto;  ///< resolved once per ring (the run-time CPU check)
  std::size_t far_ = 0;
  double tol2_ = 0.0;  ///< the previous call's squared tolerance (−1: keep every vertex)
  bool started_ = false;
  std::vector<char> keep_;
  std::vector<Piece> open_;   ///< pieces with interior vertices not split so far
  std::vector<Piece> stack_;  ///< Indices' work stack (empty between calls; kept for its buffer)
};

/// Removes vertices whose two edges are collinear within |cross| <= eps·|e1|·|e2| (also spikes).
Ring2 RemoveCollinear(const Ring2& ring, double eps = 1e-12);

struct SimplifyResult {
  Polygon2 polygon;
  double tolerance_used_m = 0.0;  ///< the tolerance of the accepted attempt (0: unsimplified)
};
/// Simplifies every ring; a ring that collapses (< 3 vertices or zero area) is dropped when it is
/// a hole. `polygon` must be valid; the result is valid.
SimplifyResult SimplifyPolygon(const Polygon2& polygon, double tolerance_m, int max_attempts = 6);

}  // namespace facet::polygon
