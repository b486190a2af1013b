// Douglas–Peucker on closed rings, and the validity-preserving polygon simplification.
#include "facet/polygon/simplify.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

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

// The chord of a piece: its start a, its direction ab (to the end) and |ab|², 1 / |ab|² (0 for
// a point chord).
struct Chord {
  double ax, ay, bx, by, len2, inv_len2;
};

// Vertices [k, j) of the scalar loop, continuing the running farthest (worst, worst_k): the squared
// distance by three cases, the first on ties (strictly greater replaces).
void FarthestScalar(const Eigen::Vector2d* p, std::size_t k, std::size_t j, const Chord& c,
                    std::size_t& worst_k, double& worst) {
  // Scalar arithmetic on the coordinates (the same products and sums as the vector expressions,
  // whose two terms commute exactly): no lane shuffles per vertex.
  const double ax = c.ax, ay = c.ay, bx = c.bx, by = c.by, len2 = c.len2, inv_len2 = c.inv_len2;
  for (; k < j; ++k) {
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

// Pieces with fewer interior vertices than one AVX step take the scalar loop (thresholds 4, 8 and
// 16 measured within 0.5 % of each other in instructions on the bench frames).
constexpr std::size_t kMinVectorVertices = 4;

#if defined(__x86_64__) && defined(__GNUC__)
// Bitwise select m ? a : b (m all ones or all zeros per lane). No blendv: GCC 12 lowers
// _mm256_blendv_pd on a compare mask to scalar code for plain AVX.
[[gnu::target("avx"), gnu::always_inline]] inline __m256d Select4(__m256d m, __m256d a, __m256d b) {
  return _mm256_or_pd(_mm256_and_pd(m, a), _mm256_andnot_pd(m, b));
}

// Four vertices per step with AVX (no FMA: each lane's d² has the scalar bits). Vertices k..k+3
// load as (x0 y0 x1 y1), (x2 y2 x3 y3); the in-lane unpacks give the lanes vertices k, k+2, k+1,
// k+3, which the index vector follows. Only for chords of positive length (a point chord takes
// the scalar loop), so "before the start" is t <= 0 alone.
[[gnu::target("avx")]] void FarthestAvx(const Eigen::Vector2d* p, std::size_t i, std::size_t j,
                                        const Chord& c, std::size_t& worst_k, double& worst) {
  const __m256d ax = _mm256_set1_pd(c.ax), ay = _mm256_set1_pd(c.ay);
  const __m256d bx = _mm256_set1_pd(c.bx), by = _mm256_set1_pd(c.by);
  const __m256d len2 = _mm256_set1_pd(c.len2), inv_len2 = _mm256_set1_pd(c.inv_len2);
  const __m256d four = _mm256_set1_pd(4.0);
  __m256d best = _mm256_set1_pd(-1.0), best_k = _mm256_set1_pd(static_cast<double>(i));
  std::size_t k = i + 1;
  const auto kd = static_cast<double>(k);
  __m256d kv = _mm256_setr_pd(kd, kd + 2.0, kd + 1.0, kd + 3.0);
  for (; k + 4 <= j; k += 4) {
    const __m256d v0 = _mm256_loadu_pd(p[k].data()), v1 = _mm256_loadu_pd(p[k + 2].data());
    const __m256d px = _mm256_sub_pd(_mm256_unpacklo_pd(v0, v1), ax);
    const __m256d py = _mm256_sub_pd(_mm256_unpackhi_pd(v0, v1), ay);
    const __m256d t = _mm256_add_pd(_mm256_mul_pd(px, bx), _mm256_mul_pd(py, by));
    const __m256d d_a = _mm256_add_pd(_mm256_mul_pd(px, px), _mm256_mul_pd(py, py));
    const __m256d qx = _mm256_sub_pd(px, bx), qy = _mm256_sub_pd(py, by);
    const __m256d d_b = _mm256_add_pd(_mm256_mul_pd(qx, qx), _mm256_mul_pd(qy, qy));
    const __m256d cross = _mm256_sub_pd(_mm256_mul_pd(bx, py), _mm256_mul_pd(by, px));
    const __m256d d_c = _mm256_mul_pd(_mm256_mul_pd(cross, cross), inv_len2);
    const __m256d before = _mm256_cmp_pd(t, _mm256_setzero_pd(), _CMP_LE_OQ);
    const __m256d after = _mm256_cmp_pd(t, len2, _CMP_GE_OQ);
    const __m256d d2 = Select4(before, d_a, Select4(after, d_b, d_c));
    // vmaxpd(d2, best) is d2 > best ? d2 : best (best on NaN), the select on gt in one step.
    const __m256d gt = _mm256_cmp_pd(d2, best, _CMP_GT_OQ);
    best = _mm256_max_pd(d2, best);
    best_k = Select4(gt, kv, best_k);
    kv = _mm256_add_pd(kv, four);
  }
  // The lanes' largest (never NaN: a lane only takes a d² greater than its best), then the lowest
  // index among the lanes holding it: each lane holds its first, so that is the first overall.
  __m256d m = _mm256_max_pd(best, _mm256_permute2f128_pd(best, best, 1));
  m = _mm256_max_pd(m, _mm256_permute_pd(m, 5));
  __m256d idx = Select4(_mm256_cmp_pd(best, m, _CMP_EQ_OQ), best_k, _mm256_set1_pd(HUGE_VAL));
  idx = _mm256_min_pd(idx, _mm256_permute2f128_pd(idx, idx, 1));
  idx = _mm256_min_pd(idx, _mm256_permute_pd(idx, 5));
  worst = _mm256_cvtsd_f64(m);
  worst_k = static_cast<std::size_t>(_mm256_cvtsd_f64(idx));
  // Clean upper halves before the baseline (legacy SSE) code that follows: GCC 12 tail-calls the
  // scalar loop below without its own vzeroupper, and dirty upper halves slow every later SSE
  // instruction of the process (measured: +30 % thread CPU on all ten bench frames).
  _mm256_zeroupper();
  FarthestScalar(p, k, j, c, worst_k, worst);
}

ChordIsa Resolve(ChordIsa isa) {
  return isa != ChordIsa::kScalar && __builtin_cpu_supports("avx") ? ChordIsa::kAvx : ChordIsa::kScalar;
}
#else
ChordIsa Resolve(ChordIsa) { return ChordIsa::kScalar; }
#endif

// Resolved isa (never kAuto).
FarthestVertex Farthest(std::span<const Eigen::Vector2d> ring, std::size_t i, std::size_t j, ChordIsa isa) {
  const std::size_t n = ring.size();
  FarthestVertex out{i, -1.0};
  if (n == 0 || j <= i + 1) return out;
  // i < j - 1 < n here; j == n is vertex 0 (no `%`: an integer division per piece).
  const Eigen::Vector2d a = ring[i];
  const Eigen::Vector2d ab = ring[j == n ? 0 : j] - a;
  const double len2 = ab.squaredNorm();
  const Chord c{a.x(), a.y(), ab.x(), ab.y(), len2, len2 > 0.0 ? 1.0 / len2 : 0.0};
  // Interior vertices k < j <= n never wrap.
  const Eigen::Vector2d* p = ring.data();
#if defined(__x86_64__) && defined(__GNUC__)
  if (j - i - 1 >= kMinVectorVertices && len2 > 0.0) {
    if (isa == ChordIsa::kAvx) {
      FarthestAvx(p, i, j, c, out.index, out.d2);
      return out;
    }
  }
#endif
  FarthestScalar(p, i + 1, j, c, out.index, out.d2);
  return out;
}

}  // namespace

FarthestVertex FarthestFromChord(std::span<const Eigen::Vector2d> ring, std::size_t i, std::size_t j,
                                 ChordIsa isa) {
  if (j > ring.size())
    throw std::invalid_argument("FarthestFromChord: j = " + std::to_string(j) + " is past the ring's " +
                                std::to_string(ring.size()) + " vertices");
  return Farthest(ring, i, j, Resolve(isa));
}

RingSimplifier::RingSimplifier(std::span<const Eigen::Vector2d> ring)
    : ring_(ring), isa_(Resolve(ChordIsa::kAuto)) {}

void RingSimplifier::Push(std::size_t first, std::size_t last, std::vector<Piece>& to) const {
  if (last <= first + 1) return;  // no vertex between: nothing to split
  Piece p{first, last};
  const FarthestVertex f = Farthest(ring_, first, last, isa_);
  p.worst_k = f.index;
  p.worst_d2 = f.d2;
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
  // pieces within τ stay open for a smaller τ. The work stack is a member: its buffer (and
  // open_'s, swapped with it) is reused by the next call, not allocated again.
  stack_.clear();
  stack_.swap(open_);
  while (!stack_.empty()) {
    const Piece p = stack_.back();
    stack_.pop_back();
    if (p.worst_d2 > tol2) {
      keep_[p.worst_k] = 1;  // an interior vertex: first < worst_k < last <= n
      Push(p.first, p.worst_k, stack_);
      Push(p.worst_k, p.last, stack_);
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
  out.reserve(kept + (third < n ? 1 : 0));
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
    keep_[p.worst_k] = 1;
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
