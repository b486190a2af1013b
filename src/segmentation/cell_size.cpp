// The cell grower's cell side from the frame (detail/cell_size.hpp).
#include "detail/cell_size.hpp"

#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace facet::detail {

namespace {

// The 2s cell's float moments (about `ref`), three fields to a register (lane 3 unused), added up
// with the scalar formulas' operations in their order, lane by lane, so the bits are the scalar
// code's: Σ(p − r') += Σ(p − r) + n·d; the diagonal Σ(p − r')² += (Σ(p − r)² + (2d)·Σ(p − r)) +
// (n·d)·d; the off-diagonal (xy, xz, yz) += ((Σ(p − r)(p − r)ᵀ + a·b) + c·e) + (n·a)·e with
// a = (dx, dx, dy), b = (Σy, Σz, Σz), c = (Σx, Σx, Σy), e = (dy, dz, dz).
struct CoarseMoments {
  Eigen::Vector3f ref = Eigen::Vector3f::Zero();
  float n = 0.0f;
#if defined(__SSE2__)
  __m128 lin = _mm_setzero_ps(), diag = _mm_setzero_ps(), off = _mm_setzero_ps();
  void Add(const RasterSums& s) {
    const __m128 d = _mm_setr_ps(s.ref.x() - ref.x(), s.ref.y() - ref.y(), s.ref.z() - ref.z(), 0.0f);
    const __m128 nv = _mm_set1_ps(s.n);
    const __m128 nd = _mm_mul_ps(nv, d);
    const __m128 sl = _mm_setr_ps(s.sx, s.sy, s.sz, 0.0f);
    n += s.n;
    lin = _mm_add_ps(lin, _mm_add_ps(sl, nd));
    const __m128 sd = _mm_setr_ps(s.sxx, s.syy, s.szz, 0.0f);
    diag = _mm_add_ps(diag, _mm_add_ps(_mm_add_ps(sd, _mm_mul_ps(_mm_add_ps(d, d), sl)), _mm_mul_ps(nd, d)));
    const __m128 so = _mm_setr_ps(s.sxy, s.sxz, s.syz, 0.0f);
    const __m128 a = _mm_shuffle_ps(d, d, _MM_SHUFFLE(3, 1, 0, 0));     // dx dx dy
    const __m128 e = _mm_shuffle_ps(d, d, _MM_SHUFFLE(3, 2, 2, 1));     // dy dz dz
    const __m128 b = _mm_shuffle_ps(sl, sl, _MM_SHUFFLE(3, 2, 2, 1));   // Σy Σz Σz
    const __m128 c = _mm_shuffle_ps(sl, sl, _MM_SHUFFLE(3, 1, 0, 0));   // Σx Σx Σy
    const __m128 na = _mm_shuffle_ps(nd, nd, _MM_SHUFFLE(3, 1, 0, 0));  // n·dx n·dx n·dy
    off = _mm_add_ps(
        off, _mm_add_ps(_mm_add_ps(_mm_add_ps(so, _mm_mul_ps(a, b)), _mm_mul_ps(c, e)), _mm_mul_ps(na, e)));
  }
  void StoreTo(RasterSums& c) const {
    alignas(16) float l[4], g[4], o[4];
    _mm_store_ps(l, lin), _mm_store_ps(g, diag), _mm_store_ps(o, off);
    c.ref = ref, c.n = n;
    c.sx = l[0], c.sy = l[1], c.sz = l[2];
    c.sxx = g[0], c.syy = g[1], c.szz = g[2];
    c.sxy = o[0], c.sxz = o[1], c.syz = o[2];
  }
#else
  RasterSums sum;
  void Add(const RasterSums& s) {
    const float dx = s.ref.x() - ref.x(), dy = s.ref.y() - ref.y(), dz = s.ref.z() - ref.z();
    RasterSums& c = sum;
    c.n += s.n;
    c.sx += s.sx + s.n * dx;
    c.sy += s.sy + s.n * dy;
    c.sz += s.sz + s.n * dz;
    c.sxx += s.sxx + 2.0f * dx * s.sx + s.n * dx * dx;
    c.sxy += s.sxy + dx * s.sy + s.sx * dy + s.n * dx * dy;
    c.sxz += s.sxz + dx * s.sz + s.sx * dz + s.n * dx * dz;
    c.syy += s.syy + 2.0f * dy * s.sy + s.n * dy * dy;
    c.syz += s.syz + dy * s.sz + s.sy * dz + s.n * dy * dz;
    c.szz += s.szz + 2.0f * dz * s.sz + s.n * dz * dz;
  }
  void StoreTo(RasterSums& c) const {
    c.ref = ref, c.n = sum.n;
    c.sx = sum.sx, c.sy = sum.sy, c.sz = sum.sz;
    c.sxx = sum.sxx, c.sxy = sum.sxy, c.sxz = sum.sxz, c.syy = sum.syy, c.syz = sum.syz, c.szz = sum.szz;
  }
#endif
};

// Adds s cell (a, b) of a 2×2 block (a: column, b: row within it) to the 2s cell's inner pixel pairs
// and δ jumps: its own, plus the pairs across the block's inner borders, which the right (a = 1) and
// lower (b = 1) s cells hold as their left and top border pairs.
inline void AddBlockPairs(const RasterSums& s, std::uint32_t a, std::uint32_t b, std::uint32_t& pairs,
                          std::uint32_t& jumps) {
  pairs += s.inner_pairs;
  jumps += s.jumps;
  if (a == 1) pairs += s.left_pairs, jumps += s.left_pairs - s.left_near;  // left/right border
  if (b == 1) pairs += s.top_pairs, jumps += s.top_pairs - s.top_near;     // upper/lower border
}

}  // namespace

CleanCellShares CountCleanCells(const CellLayout& fine, const std::vector<RasterSums>& sums) {
  std::uint32_t fine_held = 0, fine_spoilt = 0, coarse_held = 0, coarse_spoilt = 0;
  for (std::uint32_t c = 0; c < fine.count(); ++c) {
    fine_held += sums[c].inner_pairs > 0 ? 1u : 0u;
    fine_spoilt += sums[c].jumps > 0 ? 1u : 0u;
  }
  const std::uint32_t cols = (fine.cols + 1) / 2, rows = (fine.rows + 1) / 2;  // the grid of side 2s
  for (std::uint32_t cv = 0; cv < rows; ++cv)
    for (std::uint32_t cu = 0; cu < cols; ++cu) {
      std::uint32_t pairs = 0, jumps = 0;
      for (std::uint32_t b = 0; b < 2; ++b)
        for (std::uint32_t a = 0; a < 2; ++a) {
          const std::uint32_t u = 2 * cu + a, v = 2 * cv + b;
          if (u >= fine.cols || v >= fine.rows) continue;
          AddBlockPairs(sums[v * fine.cols + u], a, b, pairs, jumps);
        }
      coarse_held += pairs > 0 ? 1u : 0u;
      coarse_spoilt += jumps > 0 ? 1u : 0u;
    }
  CleanCellShares c;
  if (fine_held > 0) c.fine = 1.0 - static_cast<double>(fine_spoilt) / static_cast<double>(fine_held);
  if (coarse_held > 0) c.coarse = 1.0 - static_cast<double>(coarse_spoilt) / static_cast<double>(coarse_held);
  return c;
}

void CoarsenCells(const CellLayout& fine, const std::vector<RasterSums>& sums,
                  std::vector<RasterSums>& coarse) {
  const std::uint32_t cols = (fine.cols + 1) / 2, rows = (fine.rows + 1) / 2;
  coarse.resize(static_cast<std::size_t>(cols) * rows);
  for (std::uint32_t cv = 0; cv < rows; ++cv)
    for (std::uint32_t cu = 0; cu < cols; ++cu) {
      // Added up in locals (the moments in registers) and stored once.
      RasterSums c;
      CoarseMoments m;
      bool have_ref = false;
      for (std::uint32_t b = 0; b < 2; ++b)
        for (std::uint32_t a = 0; a < 2; ++a) {
          const std::uint32_t u = 2 * cu + a, v = 2 * cv + b;
          if (u >= fine.cols || v >= fine.rows) continue;
          const RasterSums& s = sums[v * fine.cols + u];
          AddBlockPairs(s, a, b, c.inner_pairs, c.jumps);
          if (a == 0) {  // the 2s cell's left border
            c.left_pairs = static_cast<std::uint16_t>(c.left_pairs + s.left_pairs);
            c.left_near = static_cast<std::uint16_t>(c.left_near + s.left_near);
          }
          if (b == 0) {  // its upper border
            c.top_pairs = static_cast<std::uint16_t>(c.top_pairs + s.top_pairs);
            c.top_near = static_cast<std::uint16_t>(c.top_near + s.top_near);
          }
          if (s.n == 0.0f) continue;
          if (!have_ref) m.ref = s.ref, have_ref = true;
          m.Add(s);
        }
      m.StoreTo(c);
      coarse[cv * cols + cu] = c;
    }
}

bool MayDoubleCellSide(std::uint32_t width, std::uint32_t height, std::size_t theta, std::uint32_t s) {
  const std::uint32_t twice = 2 * s;
  return twice <= 8 && std::size_t{twice} * twice <= theta && twice * 16 <= std::min(width, height);
}

}  // namespace facet::detail
