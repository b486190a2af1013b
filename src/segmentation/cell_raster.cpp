// The cell grower's raster pass (detail/cell_raster.hpp). Written so that GCC and Clang vectorise
// the per-pixel loops at the baseline ISA (SSE2 on x86-64): structure-of-arrays rows, no branch
// on validity (an invalid pixel has zero coordinates and weight 0), sums per pixel column.
#include "detail/cell_raster.hpp"

#include <algorithm>
#include <bit>

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "detail/region_grower.hpp"

namespace facet::detail {

namespace {

// The image is processed in strips of one cell row (size image rows) by at most kStrip pixel
// columns, a whole number of cells. Fixed-size member arrays: the compiler sees that they do not
// overlap (no runtime alias checks, which GCC gives up on beyond ten pointers) and they stay in L1.
constexpr std::uint32_t kStrip = 128;

struct StripRow {  // one image row of the strip; index 0 is the pixel left of the strip
  float x[kStrip + 1], y[kStrip + 1], z[kStrip + 1], w[kStrip + 1];
};

struct Strip {
  StripRow row[2];                           // the current and the previous image row
  float rx[kStrip], ry[kStrip], rz[kStrip];  // the reference (first valid pixel) of each column's cell
  struct ColumnSums {                        // over the cell row's image rows
    float n[kStrip], sx[kStrip], sy[kStrip], sz[kStrip], sxx[kStrip], sxy[kStrip], sxz[kStrip], syy[kStrip],
        syz[kStrip], szz[kStrip];
    float left_pairs[kStrip], left_near[kStrip];  // valid pairs with the left neighbour, ... closer than δ
    float up_pairs[kStrip], up_near[kStrip];      // same with the upper neighbour, rows after the first
    float top_pairs[kStrip], top_near[kStrip];    // same on the cell row's first row (across the top border)
  } sum;
};

// One pixel into r at index k (IsFinitePoint without a branch: x·0 is NaN exactly for NaN and ±inf).
inline void SplitPixel(const float* p, StripRow& r, std::uint32_t k) {
  const float px = p[0], py = p[1], pz = p[2];
  const bool ok = px * 0.0f + py * 0.0f + pz * 0.0f == 0.0f;
  r.x[k] = ok ? px : 0.0f;
  r.y[k] = ok ? py : 0.0f;
  r.z[k] = ok ? pz : 0.0f;
  r.w[k] = ok ? 1.0f : 0.0f;
}

// Copies pixels [u0 − 1, u0 + count) of image row v into r (invalid pixels: zeros, weight 0; the
// pixel left of the image: weight 0) and, when `labels` is given, writes their labels. With SSE2,
// four pixels at a time: three loads of the packed x y z floats, four shuffles to x, y and z
// vectors, the same finiteness test and selections as SplitPixel (the same bits).
// (Pixels before `u` are done: SplitRowAvx's eight at a time.)
[[gnu::always_inline]] inline void SplitRowFrom(const float* xyz, std::uint32_t width, std::uint32_t v,
                                                std::uint32_t u0, std::uint32_t count, StripRow& r,
                                                std::uint32_t* labels, std::uint32_t u) {
  const std::size_t first = static_cast<std::size_t>(v) * width + u0;
  const float* p = xyz + 3 * first;
#if defined(__SSE2__)
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
  const __m128i invalid = _mm_set1_epi32(static_cast<int>(kInvalidLabel));
  for (; u + 4 <= count; u += 4) {
    const __m128 a = _mm_loadu_ps(p + 3 * u);                          // x0 y0 z0 x1
    const __m128 b = _mm_loadu_ps(p + 3 * u + 4);                      // y1 z1 x2 y2
    const __m128 c = _mm_loadu_ps(p + 3 * u + 8);                      // z2 x3 y3 z3
    const __m128 bc = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 1, 3, 2));   // x2 y2 x3 y3
    const __m128 ab = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 2, 1));   // y0 z0 y1 z1
    const __m128 x = _mm_shuffle_ps(a, bc, _MM_SHUFFLE(2, 0, 3, 0));   // x0 x1 x2 x3
    const __m128 y = _mm_shuffle_ps(ab, bc, _MM_SHUFFLE(3, 1, 2, 0));  // y0 y1 y2 y3
    const __m128 z = _mm_shuffle_ps(ab, c, _MM_SHUFFLE(3, 0, 3, 1));   // z0 z1 z2 z3
    const __m128 ok = _mm_cmpeq_ps(
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, zero), _mm_mul_ps(y, zero)), _mm_mul_ps(z, zero)), zero);
    _mm_storeu_ps(r.x + u + 1, _mm_and_ps(ok, x));
    _mm_storeu_ps(r.y + u + 1, _mm_and_ps(ok, y));
    _mm_storeu_ps(r.z + u + 1, _mm_and_ps(ok, z));
    _mm_storeu_ps(r.w + u + 1, _mm_and_ps(ok, one));
    if (labels != nullptr)
      _mm_storeu_si128(reinterpret_cast<__m128i*>(labels + first + u),
                       _mm_andnot_si128(_mm_castps_si128(ok), invalid));
  }
#endif
  for (std::uint32_t k = u; k < count; ++k) SplitPixel(p + 3 * k, r, k + 1);
  if (labels != nullptr)
    for (std::uint32_t k = u; k < count; ++k) labels[first + k] = r.w[k + 1] != 0.0f ? 0u : kInvalidLabel;
  if (u0 == 0) {
    r.x[0] = r.y[0] = r.z[0] = r.w[0] = 0.0f;
  } else {
    SplitPixel(p - 3, r, 0);
  }
}

void SplitRowBaseline(const float* xyz, std::uint32_t width, std::uint32_t v, std::uint32_t u0,
                      std::uint32_t count, StripRow& r, std::uint32_t* labels) {
  SplitRowFrom(xyz, width, v, u0, count, r, labels, 0);
}

#if defined(__x86_64__) && defined(__GNUC__)
// Floats 0..3 (of pixels 0–3) in the low and 12..15 (of pixels 4–7) in the high 128-bit lane.
[[gnu::target("avx"), gnu::always_inline]] inline __m256 LoadHalves(const float* p) {
  return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(p)), _mm_loadu_ps(p + 12), 1);
}

// Eight pixels at a time with AVX: pixels 0–3 in the low and 4–7 in the high 128-bit lane, so
// the in-lane shuffles are SplitRow's; the same finiteness test and selections (the same bits).
[[gnu::target("avx")]] void SplitRowAvx(const float* xyz, std::uint32_t width, std::uint32_t v,
                                        std::uint32_t u0, std::uint32_t count, StripRow& r,
                                        std::uint32_t* labels) {
  const std::size_t first = static_cast<std::size_t>(v) * width + u0;
  const float* p = xyz + 3 * first;
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
  const __m256 invalid = _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(kInvalidLabel)));
  std::uint32_t u = 0;
  for (; u + 8 <= count; u += 8) {
    const __m256 a = LoadHalves(p + 3 * u), b = LoadHalves(p + 3 * u + 4), c = LoadHalves(p + 3 * u + 8);
    const __m256 bc = _mm256_shuffle_ps(b, c, _MM_SHUFFLE(2, 1, 3, 2));
    const __m256 ab = _mm256_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 2, 1));
    const __m256 x = _mm256_shuffle_ps(a, bc, _MM_SHUFFLE(2, 0, 3, 0));
    const __m256 y = _mm256_shuffle_ps(ab, bc, _MM_SHUFFLE(3, 1, 2, 0));
    const __m256 z = _mm256_shuffle_ps(ab, c, _MM_SHUFFLE(3, 0, 3, 1));
    const __m256 ok = _mm256_cmp_ps(
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(x, zero), _mm256_mul_ps(y, zero)), _mm256_mul_ps(z, zero)),
        zero, _CMP_EQ_OQ);
    _mm256_storeu_ps(r.x + u + 1, _mm256_and_ps(ok, x));
    _mm256_storeu_ps(r.y + u + 1, _mm256_and_ps(ok, y));
    _mm256_storeu_ps(r.z + u + 1, _mm256_and_ps(ok, z));
    _mm256_storeu_ps(r.w + u + 1, _mm256_and_ps(ok, one));
    if (labels != nullptr)
      _mm256_storeu_ps(reinterpret_cast<float*>(labels + first + u), _mm256_andnot_ps(ok, invalid));
  }
  SplitRowFrom(xyz, width, v, u0, count, r, labels, u);
}
#else
void SplitRowAvx(const float* xyz, std::uint32_t width, std::uint32_t v, std::uint32_t u0,
                 std::uint32_t count, StripRow& r, std::uint32_t* labels) {
  SplitRowFrom(xyz, width, v, u0, count, r, labels, 0);
}
#endif

using SplitRowFn = void (*)(const float*, std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t,
                            StripRow&, std::uint32_t*);

// The first valid pixel in [c0, c1) of the strip's row, or c1 (four weights at a time with SSE2).
std::uint32_t FirstValid(const StripRow& r, std::uint32_t c0, std::uint32_t c1) {
  std::uint32_t u = c0;
  if (u < c1 && r.w[u + 1] != 0.0f) return u;  // the common case
#if defined(__SSE2__)
  for (; u + 4 <= c1; u += 4) {
    const int valid = _mm_movemask_ps(_mm_cmpneq_ps(_mm_loadu_ps(r.w + u + 1), _mm_setzero_ps()));
    if (valid != 0) return u + static_cast<std::uint32_t>(std::countr_zero(static_cast<unsigned>(valid)));
  }
#endif
  while (u < c1 && r.w[u + 1] == 0.0f) ++u;
  return u;
}

// Gives each cell of the strip that has no reference yet the first valid pixel of the current
// row in it: its earlier rows had no valid pixel and added only zeros, whatever the reference,
// so this is the cell's first valid pixel in raster order. Returns how many cells still have none.
std::uint32_t TakeReferences(const StripRow& r, std::uint32_t size, std::uint32_t count, bool* has_ref,
                             std::uint32_t missing, Strip& s) {
  for (std::uint32_t c0 = 0, k = 0; c0 < count && missing > 0; c0 += size, ++k) {
    if (has_ref[k]) continue;
    const std::uint32_t c1 = std::min(c0 + size, count);
    const std::uint32_t u = FirstValid(r, c0, c1);
    if (u == c1) continue;
    const float x = r.x[u + 1], y = r.y[u + 1], z = r.z[u + 1];
    for (std::uint32_t c = c0; c < c1; ++c) s.rx[c] = x, s.ry[c] = y, s.rz[c] = z;
    has_ref[k] = true;
    --missing;
  }
  return missing;
}

// Adds the current row to the column sums: moments about the references, pairs with the left and
// the upper neighbour (into top_* on the cell row's first row). Branch-free: the vectoriser's loop.
// Each column's sums are one lane's chain of IEEE additions and products (no reassociation, no
// contraction: the baseline and AVX targets have no FMA), so the vector width does not change a bit.
[[gnu::always_inline]] inline void AccumulateRowBody(Strip& s, int cur, std::uint32_t count, float delta_sq,
                                                     bool first_row) {
  const StripRow& r = s.row[cur];
  const StripRow& up = s.row[1 - cur];
  float* up_pairs = first_row ? s.sum.top_pairs : s.sum.up_pairs;
  float* up_near = first_row ? s.sum.top_near : s.sum.up_near;
  for (std::uint32_t u = 0; u < count; ++u) {
    const float wt = r.w[u + 1];
    const float dx = (r.x[u + 1] - s.rx[u]) * wt, dy = (r.y[u + 1] - s.ry[u]) * wt,
                dz = (r.z[u + 1] - s.rz[u]) * wt;
    s.sum.n[u] += wt;
    s.sum.sx[u] += dx;
    s.sum.sy[u] += dy;
    s.sum.sz[u] += dz;
    s.sum.sxx[u] += dx * dx;
    s.sum.sxy[u] += dx * dy;
    s.sum.sxz[u] += dx * dz;
    s.sum.syy[u] += dy * dy;
    s.sum.syz[u] += dy * dz;
    s.sum.szz[u] += dz * dz;
    const float lx = r.x[u + 1] - r.x[u], ly = r.y[u + 1] - r.y[u], lz = r.z[u + 1] - r.z[u];
    const float left = wt * r.w[u];
    s.sum.left_pairs[u] += left;
    s.sum.left_near[u] += lx * lx + ly * ly + lz * lz < delta_sq ? left : 0.0f;
    const float ax = r.x[u + 1] - up.x[u + 1], ay = r.y[u + 1] - up.y[u + 1], az = r.z[u + 1] - up.z[u + 1];
    const float pair = wt * up.w[u + 1];
    up_pairs[u] += pair;
    up_near[u] += ax * ax + ay * ay + az * az < delta_sq ? pair : 0.0f;
  }
}

void AccumulateRowBaseline(Strip& s, int cur, std::uint32_t count, float delta_sq, bool first_row) {
  AccumulateRowBody(s, cur, count, delta_sq, first_row);
}

#if defined(__x86_64__) && defined(__GNUC__)
// The same loop compiled for AVX (8 lanes instead of SSE2's 4: half the instructions), chosen at
// run time where the CPU has it (RasterIsa::kAuto).
[[gnu::target("avx")]] void AccumulateRowAvx(Strip& s, int cur, std::uint32_t count, float delta_sq,
                                             bool first_row) {
  AccumulateRowBody(s, cur, count, delta_sq, first_row);
}
bool UseAvx(RasterIsa isa) { return isa == RasterIsa::kAuto && __builtin_cpu_supports("avx"); }
#else
void AccumulateRowAvx(Strip& s, int cur, std::uint32_t count, float delta_sq, bool first_row) {
  AccumulateRowBody(s, cur, count, delta_sq, first_row);
}
bool UseAvx(RasterIsa) { return false; }
#endif

using AccumulateRowFn = void (*)(Strip&, int, std::uint32_t, float, bool);

float SumRange(const float* a, std::uint32_t u0, std::uint32_t u1) {
  float sum = 0.0f;
  for (std::uint32_t u = u0; u < u1; ++u) sum += a[u];
  return sum;
}

// Cell k of the strip (columns [c0, c1)) from its column sums, each added up left to right.
void ReduceCell(const Strip& s, std::uint32_t c0, std::uint32_t c1, RasterSums& c) {
  c.ref = Eigen::Vector3f(s.rx[c0], s.ry[c0], s.rz[c0]);
  c.n = SumRange(s.sum.n, c0, c1);
  c.sx = SumRange(s.sum.sx, c0, c1);
  c.sy = SumRange(s.sum.sy, c0, c1);
  c.sz = SumRange(s.sum.sz, c0, c1);
  c.sxx = SumRange(s.sum.sxx, c0, c1);
  c.sxy = SumRange(s.sum.sxy, c0, c1);
  c.sxz = SumRange(s.sum.sxz, c0, c1);
  c.syy = SumRange(s.sum.syy, c0, c1);
  c.syz = SumRange(s.sum.syz, c0, c1);
  c.szz = SumRange(s.sum.szz, c0, c1);
  // Column c0's left pairs cross the cell's left border; the others are inside the cell.
  const float inner = SumRange(s.sum.left_pairs, c0 + 1, c1) + SumRange(s.sum.up_pairs, c0, c1);
  const float near = SumRange(s.sum.left_near, c0 + 1, c1) + SumRange(s.sum.up_near, c0, c1);
  c.inner_pairs = static_cast<std::uint32_t>(inner);
  c.jumps = static_cast<std::uint32_t>(inner - near);
  c.left_pairs = static_cast<std::uint16_t>(s.sum.left_pairs[c0]);
  c.left_near = static_cast<std::uint16_t>(s.sum.left_near[c0]);
  c.top_pairs = static_cast<std::uint16_t>(SumRange(s.sum.top_pairs, c0, c1));
  c.top_near = static_cast<std::uint16_t>(SumRange(s.sum.top_near, c0, c1));
}

#if defined(__SSE2__)
// Four whole cells of S (4 or 8) columns starting at column c0, SumRange's additions in its
// order (left to right; SumRange's leading 0 + a₀ is a₀, as a column sum is never −0: it starts
// at +0 and +0 + −0 is +0), one cell per lane: the columns are transposed 4×4.
template <std::uint32_t S>
struct FourCells {
  __m128 col[S];  // col[j]: column j of each of the four cells
  FourCells(const float* a, std::uint32_t c0) {
    for (std::uint32_t h = 0; h < S; h += 4) {
      __m128 r0 = _mm_loadu_ps(a + c0 + h), r1 = _mm_loadu_ps(a + c0 + S + h);
      __m128 r2 = _mm_loadu_ps(a + c0 + 2 * S + h), r3 = _mm_loadu_ps(a + c0 + 3 * S + h);
      _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
      col[h] = r0, col[h + 1] = r1, col[h + 2] = r2, col[h + 3] = r3;
    }
  }
  __m128 Sum(std::uint32_t from = 0) const {
    __m128 sum = col[from];
    for (std::uint32_t j = from + 1; j < S; ++j) sum = _mm_add_ps(sum, col[j]);
    return sum;
  }
};

template <std::uint32_t S>
void ReduceFourCells(const Strip& s, std::uint32_t c0, RasterSums* cells) {
  alignas(16) float v[16][4];
  auto sum = [&](const float* a, int field) { _mm_store_ps(v[field], FourCells<S>(a, c0).Sum()); };
  sum(s.sum.n, 0), sum(s.sum.sx, 1), sum(s.sum.sy, 2), sum(s.sum.sz, 3), sum(s.sum.sxx, 4);
  sum(s.sum.sxy, 5), sum(s.sum.sxz, 6), sum(s.sum.syy, 7), sum(s.sum.syz, 8), sum(s.sum.szz, 9);
  const FourCells<S> left_pairs(s.sum.left_pairs, c0), left_near(s.sum.left_near, c0);
  _mm_store_ps(v[10], _mm_add_ps(left_pairs.Sum(1), FourCells<S>(s.sum.up_pairs, c0).Sum()));
  _mm_store_ps(v[11], _mm_add_ps(left_near.Sum(1), FourCells<S>(s.sum.up_near, c0).Sum()));
  _mm_store_ps(v[12], left_pairs.col[0]);
  _mm_store_ps(v[13], left_near.col[0]);
  sum(s.sum.top_pairs, 14), sum(s.sum.top_near, 15);
  for (std::uint32_t k = 0; k < 4; ++k) {
    RasterSums& c = cells[k];
    const std::uint32_t first = c0 + k * S;
    c.ref = Eigen::Vector3f(s.rx[first], s.ry[first], s.rz[first]);
    c.n = v[0][k], c.sx = v[1][k], c.sy = v[2][k], c.sz = v[3][k];
    c.sxx = v[4][k], c.sxy = v[5][k], c.sxz = v[6][k], c.syy = v[7][k], c.syz = v[8][k], c.szz = v[9][k];
    c.inner_pairs = static_cast<std::uint32_t>(v[10][k]);
    c.jumps = static_cast<std::uint32_t>(v[10][k] - v[11][k]);
    c.left_pairs = static_cast<std::uint16_t>(v[12][k]);
    c.left_near = static_cast<std::uint16_t>(v[13][k]);
    c.top_pairs = static_cast<std::uint16_t>(v[14][k]);
    c.top_near = static_cast<std::uint16_t>(v[15][k]);
  }
}
#endif

// The strip's column sums into its cells' RasterSums.
void ReduceStrip(const Strip& s, std::uint32_t size, std::uint32_t count, RasterSums* cells) {
  std::uint32_t c0 = 0, k = 0;
#if defined(__SSE2__)
  if (size == 4) {
    for (; c0 + 16 <= count; c0 += 16, k += 4) ReduceFourCells<4>(s, c0, cells + k);
  } else if (size == 8) {
    for (; c0 + 32 <= count; c0 += 32, k += 4) ReduceFourCells<8>(s, c0, cells + k);
  }
#endif
  for (; c0 < count; c0 += size, ++k) ReduceCell(s, c0, std::min(c0 + size, count), cells[k]);
}

}  // namespace

std::size_t SumCells(const PointCloud& cloud, const CellLayout& L, float delta_sq,
                     CellGrowWorkspace::Buffers& b, std::vector<std::uint32_t>& labels, RasterIsa isa) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points are read as packed x y z floats");
  b.sums.resize(L.count());
  labels.resize(cloud.size());
  const float* xyz = cloud.points.data()->data();
  const std::uint32_t strip = (kStrip / L.size) * L.size;  // whole cells (size <= 16)
  const bool avx = UseAvx(isa);
  const AccumulateRowFn accumulate_row = avx ? AccumulateRowAvx : AccumulateRowBaseline;
  const SplitRowFn split_row = avx ? SplitRowAvx : SplitRowBaseline;
  Strip s;
  for (std::uint32_t v0 = 0; v0 < L.height; v0 += L.size) {
    const std::uint32_t v1 = std::min(v0 + L.size, L.height);
    RasterSums* cell_row = b.sums.data() + static_cast<std::size_t>(v0 / L.size) * L.cols;
    for (std::uint32_t u0 = 0; u0 < L.width; u0 += strip) {
      const std::uint32_t count = std::min(strip, L.width - u0);
      s.sum = Strip::ColumnSums{};
      std::fill_n(s.rx, kStrip, 0.0f);  // a cell without a valid pixel keeps the zero reference
      std::fill_n(s.ry, kStrip, 0.0f);
      std::fill_n(s.rz, kStrip, 0.0f);
      bool has_ref[kStrip] = {};
      std::uint32_t missing = (count + L.size - 1) / L.size;
      int cur = 0;
      // The row above the cell row (its pixels' upper neighbours; weight 0 above the image).
      if (v0 > 0) {
        split_row(xyz, L.width, v0 - 1, u0, count, s.row[1], nullptr);
      } else {
        std::fill_n(s.row[1].w, kStrip + 1, 0.0f);
      }
      for (std::uint32_t v = v0; v < v1; ++v) {
        split_row(xyz, L.width, v, u0, count, s.row[cur], labels.data());
        if (missing > 0) missing = TakeReferences(s.row[cur], L.size, count, has_ref, missing, s);
        accumulate_row(s, cur, count, delta_sq, v == v0);
        cur = 1 - cur;
      }
      ReduceStrip(s, L.size, count, cell_row + u0 / L.size);
    }
  }
  std::size_t valid = 0;
  for (const RasterSums& c : b.sums) valid += static_cast<std::size_t>(c.n);
  return valid;
}

}  // namespace facet::detail
