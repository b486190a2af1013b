// Marching squares over a label grid (detail/label_contours.hpp).
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "detail/label_contours.hpp"
#include "detail/parallel.hpp"

namespace facet::polygon::detail {
namespace {

// Corner k of cell (i, j): c0 = (i, j), c1 = (i+1, j), c2 = (i+1, j+1), c3 = (i, j+1). Edge k of
// the cell lies between corners k and k+1; entering through edge k, corner k is the region pixel.
constexpr std::array<int, 4> kCornerDu{0, 1, 1, 0};
constexpr std::array<int, 4> kCornerDv{0, 0, 1, 1};
constexpr std::array<int, 4> kDirDu{1, 0, -1, 0};
constexpr std::array<int, 4> kDirDv{0, 1, 0, -1};
// Leaving a cell through edge e moves to the cell (i, j) + (kExitDi[e], kExitDj[e]).
constexpr std::array<int, 4> kExitDi{0, 1, 0, -1};
constexpr std::array<int, 4> kExitDj{-1, 0, 1, 0};

class Grid {
 public:
  Grid(const std::vector<std::uint32_t>& labels, std::uint32_t width, std::uint32_t height)
      : labels_(labels.data()), w_(static_cast<int>(width)), h_(static_cast<int>(height)) {}
  std::uint32_t At(int u, int v) const {
    if (u < 0 || v < 0 || u >= w_ || v >= h_) return 0;
    return labels_[static_cast<std::size_t>(v) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(u)];
  }
  const std::uint32_t* Row(int v) const { return labels_ + static_cast<std::size_t>(v) * static_cast<std::size_t>(w_); }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  const std::uint32_t* labels_;
  int w_, h_;
};

// One step of a walk: in cell (i, j), entered through edge k (corner k = F is the label's pixel),
// left through edge `exit`; `saddle`: the diagonal corner k+2 is the label too. `pixel`: F's index.
struct Step {
  int i, j, k, exit;
  bool saddle;
  std::uint32_t pixel;
};

// Walks the ring through (i0, j0, k0), marking visited[F] bit k (kBanded: only for the pixels F
// with index in [mark_begin, mark_end), a band's rows, see TraceBand) and calling on_step for every
// step.
// The cell's corner c0 = (i, j) is tracked as a linear index (c0 + offset[c] is corner c), so a
// cell inside the grid reads its two corners without bounds checks; only cells on the grid's
// border (i or j at −1 or at the last column/row) take the checked path.
template <bool kBanded = false, class OnStep>
void Walk(const Grid& grid, std::uint32_t label, int i0, int j0, int k0, std::vector<std::uint8_t>& visited,
          std::ptrdiff_t mark_begin, std::ptrdiff_t mark_end, OnStep&& on_step) {
  const std::uint32_t* labels = grid.Row(0);
  std::uint8_t* seen = visited.data();
  const std::ptrdiff_t w = grid.width();
  const std::array<std::ptrdiff_t, 4> offset{0, 1, w + 1, w};       // corner c of the cell
  const std::array<std::ptrdiff_t, 4> move{-w, 1, w, -1};           // leaving through edge e
  const auto last_i = static_cast<unsigned>(grid.width() - 1), last_j = static_cast<unsigned>(grid.height() - 1);
  int i = i0, j = j0, k = k0;
  std::ptrdiff_t c0 = static_cast<std::ptrdiff_t>(j) * w + i;
  do {
    const std::ptrdiff_t f = c0 + offset[static_cast<std::size_t>(k)];
    if (!kBanded || (f >= mark_begin && f < mark_end))
      seen[f] = static_cast<std::uint8_t>(seen[f] | (1u << k));
    const std::size_t k2 = static_cast<std::size_t>((k + 2) & 3), k3 = static_cast<std::size_t>((k + 3) & 3);
    bool b3, b2;
    if (static_cast<unsigned>(i) < last_i && static_cast<unsigned>(j) < last_j) {  // all four corners inside
      b3 = labels[c0 + offset[k3]] != label;
      b2 = labels[c0 + offset[k2]] != label;
    } else {
      b3 = grid.At(i + kCornerDu[k3], j + kCornerDv[k3]) != label;
      b2 = grid.At(i + kCornerDu[k2], j + kCornerDv[k2]) != label;
    }
    const int exit = b3 ? static_cast<int>(k3) : b2 ? static_cast<int>(k2) : (k + 1) & 3;
    on_step(Step{i, j, k, exit, b3 && !b2, static_cast<std::uint32_t>(f)});
    i += kExitDi[static_cast<std::size_t>(exit)];
    j += kExitDj[static_cast<std::size_t>(exit)];
    c0 += move[static_cast<std::size_t>(exit)];
    k = (exit + 2) & 3;
  } while (!(i == i0 && j == j0 && k == k0));
}

// Bit b set: the pair (row[b], row[b + 1]) differs, b < 8 (two SSE2 compares).
unsigned DifferingPairs(const std::uint32_t* row) {
#if defined(__SSE2__)
  const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row));
  const __m128i a1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 4));
  const __m128i b0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 1));
  const __m128i b1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 5));
  const int eq0 = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(a0, b0)));
  const int eq1 = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(a1, b1)));
  return ~static_cast<unsigned>(eq0 | (eq1 << 4)) & 0xFFu;
#else
  unsigned mask = 0;
  for (unsigned b = 0; b < 8; ++b) mask |= (row[b] != row[b + 1] ? 1u : 0u) << b;
  return mask;
#endif
}

// Whether the 16 pairs (row[b], row[b + 1]), b < 16, are all equal: one mask for four compares
// (most blocks of a frame lie inside one region or the background).
bool PairsAllEqual16(const std::uint32_t* row) {
#if defined(__SSE2__)
  __m128i eq = _mm_set1_epi32(-1);
  for (int q = 0; q < 16; q += 4) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + q));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + q + 1));
    eq = _mm_and_si128(eq, _mm_cmpeq_epi32(a, b));
  }
  return _mm_movemask_ps(_mm_castsi128_ps(eq)) == 0xF;
#else
  for (int b = 0; b < 16; ++b)
    if (row[b] != row[b + 1]) return false;
  return true;
#endif
}

// Every ring has a step between two horizontal neighbours: scans those pairs (−1 ≤ u < W) of rows
// [v_begin, v_end) once and starts a walk at each unvisited one. start(label, i, j, k) walks one
// ring. Blocks of 8 pairs are compared at once and only their differing pairs visited (no branch
// per equal pair).
template <class Start>
void ScanRings(const Grid& grid, int v_begin, int v_end, std::vector<std::uint8_t>& visited, Start&& start) {
  const int w = grid.width();
  constexpr int kBlock = 8;
  for (int v = v_begin; v < v_end; ++v) {
    const std::uint32_t* row = grid.Row(v);
    const std::uint8_t* seen = visited.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(w);
    auto pair = [&](int u, std::uint32_t left, std::uint32_t right) {  // pixels u and u + 1 differ
      if (left != 0 && !(seen[u] & 1u)) start(left, u, v, 0);            // F = (u, v), edge 0 of cell (u, v)
      if (right != 0 && !(seen[u + 1] & 4u)) start(right, u, v - 1, 2);  // F = (u+1, v), edge 2 of cell (u, v−1)
    };
    if (row[0] != 0) pair(-1, 0, row[0]);
    int u = 0;
    // Blocks of 16 pairs that are all equal are skipped with one test; the others are visited
    // in their two blocks of 8, in order (the rings start in the same order as pair by pair).
    for (; u + 2 * kBlock < w; u += 2 * kBlock) {
      if (PairsAllEqual16(row + u)) continue;
      const unsigned mask16 = DifferingPairs(row + u) | (DifferingPairs(row + u + kBlock) << kBlock);
      for (unsigned mask = mask16; mask != 0; mask &= mask - 1) {
        const int p = u + std::countr_zero(mask);
        pair(p, row[p], row[p + 1]);
      }
    }
    for (; u + kBlock < w; u += kBlock)
      for (unsigned mask = DifferingPairs(row + u); mask != 0; mask &= mask - 1) {
        const int p = u + std::countr_zero(mask);
        pair(p, row[p], row[p + 1]);
      }
    for (; u + 1 < w; ++u)
      if (row[u] != row[u + 1]) pair(u, row[u], row[u + 1]);
    if (row[w - 1] != 0) pair(w - 1, row[w - 1], 0);
  }
}

}  // namespace

std::vector<ContourRing> TraceLabelContours(const std::vector<std::uint32_t>& labels, std::uint32_t width,
                                            std::uint32_t height) {
  const Grid grid(labels, width, height);
  std::vector<std::uint8_t> visited(static_cast<std::size_t>(width) * height, 0);
  std::vector<ContourRing> rings;
  const auto all = static_cast<std::ptrdiff_t>(visited.size());
  ScanRings(grid, 0, grid.height(), visited, [&](std::uint32_t label, int i0, int j0, int k0) {
    ContourRing ring;
    ring.label = label;
    long long twice_area_x4 = 0;  // shoelace on doubled coordinates
    long long first_x = 0, first_y = 0, prev_x = 0, prev_y = 0;
    Walk(grid, label, i0, j0, k0, visited, 0, all, [&](const Step& s) {
      const int fu = s.i + kCornerDu[s.k], fv = s.j + kCornerDv[s.k];
      ring.vertices.push_back({s.pixel, static_cast<std::uint8_t>(s.k)});
      const long long x = 2LL * fu + kDirDu[s.k], y = 2LL * fv + kDirDv[s.k];
      if (ring.vertices.size() == 1) {
        first_x = x;
        first_y = y;
      } else {
        twice_area_x4 += prev_x * y - prev_y * x;
      }
      prev_x = x;
      prev_y = y;
    });
    twice_area_x4 += prev_x * first_y - prev_y * first_x;
    ring.signed_area_px = static_cast<double>(twice_area_x4) / 8.0;
    rings.push_back(std::move(ring));
  });
  return rings;
}

namespace {

// The rings whose first scan step (their leftmost horizontal step of their top row: where the
// serial scan starts them) lies in rows [v0, v1), in the serial scan's order, each walked from
// that step, so with its vertices in the serial order. `visited` is marked in those rows only (a
// band's scan reads no other rows), so bands run at once on one array. A ring met in the band
// that has a horizontal step above v0 started in an earlier band: it is walked (marking the band's
// steps) and dropped.
template <bool kBanded>
void TraceBand(const Grid& grid, const SinglePixelDrop* drop, int v0, int v1,
               std::vector<std::uint8_t>& visited, CornerRings& out) {
  const int w = grid.width(), h = grid.height();
  const auto band_begin = static_cast<std::ptrdiff_t>(v0) * w, band_end = static_cast<std::ptrdiff_t>(v1) * w;
  // Room for a vertex per four pixels up front (memory only; pages are touched as they fill):
  // noisy frames reach a vertex per eight pixels, and growing by doubling copied every vertex.
  out.vertices.reserve(static_cast<std::size_t>(band_end - band_begin) / 4);
  const std::size_t drop_labels = drop ? drop->labels.size() : 0;
  if (drop) {
    out.dropped.assign(drop_labels, 0);
    out.dropped_island_box.assign(drop_labels, kEmptyCornerBox);
  }
  // Single-pixel rings to drop instead of walking. The scan meets a ring first at its leftmost
  // horizontal step of its top row: an isolated pixel F of the label from its left neighbour
  // (k0 = 2), a one-pixel hole G from the label's pixel on its left (k0 = 0, F = G − 1), so each
  // case is tested in its own branch only. The walk would mark bit k of F for each of its steps;
  // the scan reads only bits 0 (G right of F) and 2 (G left of F), so those are marked as the
  // walk marks them.
  auto dropped_island = [&](std::uint32_t label, int fu, int fv) {
    if (grid.At(fu + 1, fv) != label && grid.At(fu, fv - 1) != label && grid.At(fu, fv + 1) != label &&
        drop->Below(label, fu, fv, false)) {  // F's left neighbour differs: the step from it
      // F alone: the ring around its square; a corner where a diagonal neighbour carries the
      // label is a saddle and moves 1/64 px towards F's centre (as in the walk below).
      visited[static_cast<std::size_t>(fv) * static_cast<std::size_t>(w) + static_cast<std::size_t>(fu)] |=
          0xF;
      constexpr int kHalf = kCornerScale / 2;
      std::array<std::int32_t, 4>& box = out.dropped_island_box[label];
      for (const int du : {-1, 1})
        for (const int dv : {-1, 1}) {
          const bool saddle = grid.At(fu + du, fv + dv) == label;
          const std::int32_t x = kCornerScale * fu + du * kHalf - (saddle ? du : 0);
          const std::int32_t y = kCornerScale * fv + dv * kHalf - (saddle ? dv : 0);
          box = {std::min(box[0], x), std::min(box[1], y), std::max(box[2], x), std::max(box[3], y)};
        }
      ++out.dropped[label];
      return true;
    }
    return false;
  };
  auto dropped_hole = [&](std::uint32_t label, int gu, int gv) {
    if (gu + 1 >= w || gv < 1 || gv + 1 >= h) return false;  // gu >= 1: F = G − 1 is in the grid
    const std::uint32_t* above = grid.Row(gv - 1) + gu;
    const std::uint32_t* row = grid.Row(gv) + gu;
    const std::uint32_t* below = grid.Row(gv + 1) + gu;
    if (row[1] != label || above[0] != label || below[0] != label || above[-1] != label ||
        above[1] != label || below[-1] != label || below[1] != label || !drop->Below(label, gu, gv, true))
      return false;
    const std::size_t g =
        static_cast<std::size_t>(gv) * static_cast<std::size_t>(w) + static_cast<std::size_t>(gu);
    visited[g - 1] |= 1u;  // F = G − 1, G on its right
    visited[g + 1] |= 4u;  // F = G + 1, G on its left
    ++out.dropped[label];
    return true;
  };
  ScanRings(grid, v0, v1, visited, [&](std::uint32_t label, int i0, int j0, int k0) {
    // k0 = 0: F = (i0, j0), G = F + (1, 0); k0 = 2: F = (i0 + 1, j0 + 1), G = F − (1, 0).
    if (label < drop_labels &&
        (k0 == 0 ? dropped_hole(label, i0 + 1, j0) : dropped_island(label, i0 + 1, j0 + 1)))
      return;
    CornerRing ring;
    ring.label = label;
    ring.first = static_cast<std::uint32_t>(out.vertices.size());
    bool earlier = false;  // a horizontal step (k = 0 or 2) above the band: started before it
    Walk<kBanded>(grid, label, i0, j0, k0, visited, band_begin, band_end, [&](const Step& s) {
      if constexpr (kBanded)
        earlier = earlier || ((s.k & 1) == 0 && static_cast<std::ptrdiff_t>(s.pixel) < band_begin);
      if (s.exit == ((s.k + 2) & 3)) return;  // straight on: no corner
      // The cell's centre is the pixel corner; at a saddle, 1/64 px towards F's centre.
      constexpr int kHalf = kCornerScale / 2;
      CornerVertex c{kCornerScale * s.i + kHalf, kCornerScale * s.j + kHalf, s.pixel};
      if (s.saddle) {
        c.x += kCornerDu[s.k] == 1 ? 1 : -1;
        c.y += kCornerDv[s.k] == 1 ? 1 : -1;
      }
      out.vertices.push_back(c);
    });
    if (kBanded && earlier) {
      out.vertices.resize(ring.first);
      return;
    }
    ring.count = static_cast<std::uint32_t>(out.vertices.size()) - ring.first;
    long long twice_area = 0;  // [px² / kCornerScale²]: shoelace, the closing edge (last, first) apart
    const CornerVertex* v = out.vertices.data() + ring.first;
    for (std::uint32_t a = 0; a + 1 < ring.count; ++a)
      twice_area += static_cast<long long>(v[a].x) * v[a + 1].y - static_cast<long long>(v[a].y) * v[a + 1].x;
    if (ring.count > 0)
      twice_area += static_cast<long long>(v[ring.count - 1].x) * v[0].y - static_cast<long long>(v[ring.count - 1].y) * v[0].x;
    ring.signed_area_px = static_cast<double>(twice_area) / (2.0 * kCornerScale * kCornerScale);
    // A walked ring certainly below its filter (its pixel area times the lift's bound over its
    // box) is not stored either; an outer ring's box still enters the region's box.
    if (label < drop_labels && ring.count > 0) {
      std::int32_t x0 = v[0].x, x1 = x0, y0 = v[0].y, y1 = y0;
      for (std::uint32_t a = 1; a < ring.count; ++a) {
        x0 = std::min(x0, v[a].x);
        x1 = std::max(x1, v[a].x);
        y0 = std::min(y0, v[a].y);
        y1 = std::max(y1, v[a].y);
      }
      const bool hole = ring.signed_area_px < 0.0;
      if (drop->Below(label, std::abs(ring.signed_area_px), x0 / double(kCornerScale),
                      y0 / double(kCornerScale), x1 / double(kCornerScale), y1 / double(kCornerScale),
                      hole)) {
        if (!hole) {
          std::array<std::int32_t, 4>& box = out.dropped_island_box[label];
          box = {std::min(box[0], x0), std::min(box[1], y0), std::max(box[2], x1), std::max(box[3], y1)};
        }
        ++out.dropped[label];
        out.vertices.resize(ring.first);
        return;
      }
    }
    out.rings.push_back(ring);
  });
}

}  // namespace

CornerRings TraceCornerRings(const std::vector<std::uint32_t>& labels, std::uint32_t width,
                             std::uint32_t height, const SinglePixelDrop* drop, std::size_t bands) {
  const Grid grid(labels, width, height);
  std::vector<std::uint8_t> visited(static_cast<std::size_t>(width) * height, 0);
  const int h = grid.height();
  const std::size_t b_count = std::clamp<std::size_t>(bands, 1, std::max<std::size_t>(height, 1));
  if (b_count == 1) {
    CornerRings out;
    TraceBand<false>(grid, drop, 0, h, visited, out);
    return out;
  }
  // Band b holds rows [b·H/B, (b+1)·H/B); the bands' rings, one after the other, are the serial
  // scan's (its order is row by row).
  const auto row = [&](std::size_t b) { return static_cast<int>(b * height / b_count); };
  std::vector<CornerRings> part(b_count);
  ForEachIndex(Parallel{false}, b_count,
               [&](std::size_t b) { TraceBand<true>(grid, drop, row(b), row(b + 1), visited, part[b]); });
  CornerRings out = std::move(part[0]);
  for (std::size_t b = 1; b < b_count; ++b) {
    const auto offset = static_cast<std::uint32_t>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), part[b].vertices.begin(), part[b].vertices.end());
    for (CornerRing r : part[b].rings) {
      r.first += offset;
      out.rings.push_back(r);
    }
    for (std::size_t l = 0; l < out.dropped.size(); ++l) {
      out.dropped[l] += part[b].dropped[l];
      std::array<std::int32_t, 4>& box = out.dropped_island_box[l];
      const std::array<std::int32_t, 4>& other = part[b].dropped_island_box[l];
      box = {std::min(box[0], other[0]), std::min(box[1], other[1]), std::max(box[2], other[2]),
             std::max(box[3], other[3])};
    }
  }
  return out;
}

Eigen::Vector2d ImagePosition(const ContourVertex& v, std::uint32_t width) {
  const double u = static_cast<double>(v.pixel % width), r = static_cast<double>(v.pixel / width);
  return {u + 0.5 * kDirDu[v.dir], r + 0.5 * kDirDv[v.dir]};
}

Eigen::Vector2i OtherPixel(const ContourVertex& v, std::uint32_t width) {
  return {static_cast<int>(v.pixel % width) + kDirDu[v.dir], static_cast<int>(v.pixel / width) + kDirDv[v.dir]};
}

std::vector<ContourVertex> RemoveCollinearVertices(const std::vector<ContourVertex>& ring, std::uint32_t width) {
  const std::size_t n = ring.size();
  if (n <= 4) return ring;
  auto pos2 = [width](const ContourVertex& v) {
    return Eigen::Vector2i(2 * static_cast<int>(v.pixel % width) + kDirDu[v.dir],
                           2 * static_cast<int>(v.pixel / width) + kDirDv[v.dir]);
  };
  std::vector<ContourVertex> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2i a = pos2(ring[(k + n - 1) % n]), b = pos2(ring[k]), c = pos2(ring[(k + 1) % n]);
    const long long cross = static_cast<long long>(b.x() - a.x()) * (c.y() - b.y()) -
                            static_cast<long long>(b.y() - a.y()) * (c.x() - b.x());
    if (cross != 0) out.push_back(ring[k]);
  }
  return out.size() >= 3 ? out : ring;
}

}  // namespace facet::polygon::detail
