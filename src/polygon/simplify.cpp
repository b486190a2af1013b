// Douglas–Peucker on closed rings, and the validity-preserving polygon simplification.
#include "facet/polygon/simplify.hpp"

#include <cmath>
#include <utility>

namespace facet::polygon {
namespace {

double DistanceToChord(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return (p - a).norm();
  const double t = (p - a).dot(ab) / len2;
  if (t <= 0.0) return (p - a).norm();
  if (t >= 1.0) return (p - b).norm();
  return std::abs(ab.x() * (p.y() - a.y()) - ab.y() * (p.x() - a.x())) / std::sqrt(len2);
}

// The farthest vertex of piece (first, last) from its chord segment (last may be n: wraps),
// by squared distance (the same order as the distances, no root); the first one on ties.
void FarthestInPiece(std::span<const Eigen::Vector2d> ring, std::size_t i, std::size_t j, std::size_t& worst_k,
                     double& worst) {
  const std::size_t n = ring.size();
  const Eigen::Vector2d a = ring[i % n];
  const Eigen::Vector2d ab = ring[j % n] - a;
  const double len2 = ab.squaredNorm();
  const double inv_len2 = len2 > 0.0 ? 1.0 / len2 : 0.0;
  worst = -1.0;
  worst_k = i;
  // Interior vertices k < j <= n never wrap. Scalar arithmetic on the coordinates (the same
  // products and sums as the vector expressions, whose two terms commute exactly): no lane
  // shuffles per vertex.
  const double ax = a.x(), ay = a.y(), bx = ab.x(), by = ab.y();
  const Eigen::Vector2d* p = ring.data();
  for (std::size_t k = i + 1; k < j; ++k) {
    const double px = p[k].x() - ax, py = p[k].y() - ay;
    const double t = px * bx + py * by;
    double d2;
    if (t <= 0.0 || len2 == 0.0) {
      d2 = px * px + py * py;
    } else if (t >= len2) {
      const double qx = px - bx, qy = py - by;
      d2 = qx * qx + qy * qy;
    } else {
      const double cross = bx * py - by * px;
      d2 = cross * cross * inv_len2;
    }
    if (d2 > worst) {
      worst = d2;
      worst_k = k;
    }
  }
}

}  // namespace

RingSimplifier::RingSimplifier(std::span<const Eigen::Vector2d> ring) : ring_(ring) {}

void RingSimplifier::Push(std::size_t first, std::size_t last, std::vector<Piece>& to) const {
  if (last <= first + 1) return;  // no vertex between: nothing to split
  Piece p{first, last};
  FarthestInPiece(ring_, first, last, p.worst_k, p.worst_d2);
  to.push_back(p);
}

// Anchors: vertex 0 and the vertex farthest from it.
void RingSimplifier::Start() {
  const std::size_t n = ring_.size();
  far_ = 0;
  double far_d = -1.0;
  for (std::size_t k = 1; k < n; ++k) {
    const double d = (ring_[k] - ring_[0]).squaredNorm();
    if (d > far_d) {
      far_d = d;
      far_ = k;
    }
  }
  keep_.assign(n, 0);
  keep_[0] = keep_[far_] = 1;
  open_.clear();
  Push(0, far_, open_);
  Push(far_, n, open_);
  started_ = true;
}

std::vector<std::size_t> RingSimplifier::Indices(double tolerance_m) {
  const std::size_t n = ring_.size();
  std::vector<std::size_t> out;
  if (n <= 3) {
    for (std::size_t k = 0; k < n; ++k) out.push_back(k);
    return out;
  }
  const double tol2 = tolerance_m > 0.0 ? tolerance_m * tolerance_m : -1.0;  // τ <= 0: keep every vertex
  if (!started_ || tol2 > tol2_) Start();
  tol2_ = tol2;
  // Split every open piece whose farthest vertex is beyond τ, then its halves, and so on; the
  // pieces within τ stay open for a smaller τ.
  std::vector<Piece> stack;
  stack.swap(open_);
  while (!stack.empty()) {
    const Piece p = stack.back();
    stack.pop_back();
    if (p.worst_d2 > tol2) {
      keep_[p.worst_k % n] = 1;
      Push(p.first, p.worst_k, stack);
      Push(p.worst_k, p.last, stack);
    } else {
      open_.push_back(p);
    }
  }
  std::size_t kept = 0;
  for (const char k : keep_) kept += k ? 1 : 0;
  // Fewer than 3 kept: also the vertex farthest from the anchor chord (for this call only).
  std::size_t third = n;
  if (kept < 3) {
    double best_d = -1.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double d = DistanceToChord(ring_[k], ring_[0], ring_[far_]);
      if (d > best_d) {
        best_d = d;
        third = k;
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    if (keep_[k] || k == third) out.push_back(k);
  return out;
}

bool RingSimplifier::Split(std::size_t first) {
  if (!started_) return false;
  for (std::size_t i = 0; i < open_.size(); ++i) {
    if (open_[i].first != first) continue;
    const Piece p = open_[i];
    open_[i] = open_.back();
    open_.pop_back();
    keep_[p.worst_k % ring_.size()] = 1;
    Push(p.first, p.worst_k, open_);
    Push(p.worst_k, p.last, open_);
    return true;
  }
  return false;
}

std::vector<std::size_t> SimplifyRingIndices(const Ring2& ring, double tolerance_m) {
  return SimplifyRingIndices(std::span<const Eigen::Vector2d>(ring), tolerance_m);
}

std::vector<std::size_t> SimplifyRingIndices(std::span<const Eigen::Vector2d> ring, double tolerance_m) {
  return RingSimplifier(ring).Indices(tolerance_m);
}

Ring2 SimplifyRing(const Ring2& ring, double tolerance_m) {
  Ring2 out;
  for (const std::size_t k : SimplifyRingIndices(ring, tolerance_m)) out.push_back(ring[k]);
  return out;
}

Ring2 RemoveCollinear(const Ring2& ring, double eps) {
  Ring2 out = ring;
  bool changed = true;
  while (changed && out.size() > 3) {
    changed = false;
    Ring2 next;
    next.reserve(out.size());
    const std::size_t n = out.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d& prev = next.empty() ? out[n - 1] : next.back();
      const Eigen::Vector2d& cur = out[i];
      const Eigen::Vector2d& nxt = out[(i + 1) % n];
      const Eigen::Vector2d e1 = cur - prev, e2 = nxt - cur;
      const double cross = e1.x() * e2.y() - e1.y() * e2.x();
      if (std::abs(cross) <= eps * e1.norm() * e2.norm() || cur == prev) {
        changed = true;
        continue;
      }
      next.push_back(cur);
    }
    if (next.size() < 3) break;
    out = std::move(next);
  }
  return out;
}

SimplifyResult SimplifyPolygon(const Polygon2& polygon, double tolerance_m, int max_attempts) {
  double tolerance = tolerance_m;
  for (int attempt = 0; attempt < max_attempts && tolerance > 0.0; ++attempt, tolerance *= 0.5) {
    Polygon2 candidate;
    candidate.outer = SimplifyRing(polygon.outer, tolerance);
    if (candidate.outer.size() < 3 || SignedArea(candidate.outer) <= 0.0) continue;
    for (const Ring2& hole : polygon.holes) {
      Ring2 h = SimplifyRing(hole, tolerance);
      if (h.size() >= 3 && SignedArea(h) < 0.0) candidate.holes.push_back(std::move(h));
    }
    if (IsValid(candidate)) return {std::move(candidate), tolerance};
  }
  return {polygon, 0.0};
}

}  // namespace facet::polygon
