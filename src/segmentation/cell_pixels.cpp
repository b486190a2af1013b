// The cell grower's per-pixel labels (step 5 of cell_growing.hpp): pixels of planar cells inside
// a region take its label directly; the pixels of border and non-planar cells next to regions
// take the nearest plane within γ when δ-connected to that region's pixels.
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "detail/cell_layout.hpp"
#include "detail/neighborhoods.hpp"

namespace facet::detail {

namespace {

// kWhole: tested per pixel, but every valid pixel took the cell's own region (moments from the cell).
// tentative[] of the pixels of cells next to no region: not tested yet; the flood tests them
// against the plane of the region that reaches them.
constexpr std::uint32_t kUntested = 0xFFFFFFFFu;

// kFlooded: a kNoRegion cell that the flood entered (some of its pixels may have a label).
enum CellMode : std::uint8_t { kNoRegion = 0, kDirect = 1, kPerPixel = 2, kWhole = 3, kFlooded = 4 };

// The distinct region ids of cell c and its 8 neighbouring cells (own first, then the neighbours
// in raster order); returns how many (<= 9). all_own: every neighbouring cell has c's region.
int RegionsAround(const CellLayout& L, const std::vector<std::uint32_t>& cell_region, std::uint32_t c,
                  std::uint32_t (&out)[9], bool& all_own) {
  const std::uint32_t own = cell_region[c];
  const std::uint32_t cu = c % L.cols, cv = c / L.cols;
  int n = 0;
  if (own != 0) out[n++] = own;
  auto add = [&](std::uint32_t r) {
    if (r == 0) return;
    bool seen = false;
    for (int k = 0; k < n; ++k) seen = seen || out[k] == r;
    if (!seen) out[n++] = r;
  };
  if (cu > 0 && cv > 0 && cu + 1 < L.cols && cv + 1 < L.rows) {  // interior: all eight neighbours
    const std::uint32_t* up = cell_region.data() + c - L.cols - 1;
    const std::uint32_t* mid = cell_region.data() + c - 1;
    const std::uint32_t* down = cell_region.data() + c + L.cols - 1;
    const std::uint32_t r[8] = {up[0], up[1], up[2], mid[0], mid[2], down[0], down[1], down[2]};
    std::uint32_t differ = 0;
    for (std::uint32_t x : r) differ |= x ^ own;
    all_own = differ == 0;
    if (all_own) return n;
    for (std::uint32_t x : r) add(x);
    return n;
  }
  all_own = true;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const int u = static_cast<int>(cu) + du, v = static_cast<int>(cv) + dv;
      if ((du == 0 && dv == 0) || u < 0 || v < 0 || u >= static_cast<int>(L.cols) ||
          v >= static_cast<int>(L.rows))
        continue;
      const std::uint32_t r =
          cell_region[static_cast<std::uint32_t>(v) * L.cols + static_cast<std::uint32_t>(u)];
      if (r != own) all_own = false;
      add(r);
    }
  return n;
}

// Row [u0, u1) of labels: every 0 becomes `id` (invalid pixels keep kInvalidLabel).
inline void LabelFreePixels(std::uint32_t* row, std::uint32_t u0, std::uint32_t u1, std::uint32_t id) {
  std::uint32_t u = u0;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128(), value = _mm_set1_epi32(static_cast<int>(id));
  for (; u + 4 <= u1; u += 4) {
    const __m128i l = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + u));
    const __m128i free = _mm_cmpeq_epi32(l, zero);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(row + u), _mm_or_si128(l, _mm_and_si128(free, value)));
  }
#endif
  for (; u < u1; ++u) row[u] = row[u] == 0 ? id : row[u];
}

// Pixels off the image border (the 8 neighbours exist): whether one of them has label `value`,
// eight loads compared at once with SSE2 (three row loads that stay inside the image).
inline bool AnyNeighborIs(const std::uint32_t* labels, std::uint32_t i, std::uint32_t width,
                          std::uint32_t value) {
#if defined(__SSE2__)
  const __m128i x = _mm_set1_epi32(static_cast<int>(value));
  auto eq = [&](const std::uint32_t* p) {
    return _mm_movemask_ps(
        _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)), x)));
  };
  // Up: i − w − 1 .. i − w + 1 in lanes 0..2; middle: i − 1, i + 1 in lanes 0, 2; down:
  // i + w − 1 .. i + w + 1 in lanes 1..3.
  return ((eq(labels + i - width - 1) & 0x7) | (eq(labels + i - 1) & 0x5) |
          (eq(labels + i + width - 2) & 0xE)) != 0;
#else
  const std::uint32_t* up = labels + i - width;
  const std::uint32_t* down = labels + i + width;
  return up[-1] == value || up[0] == value || up[1] == value || labels[i - 1] == value ||
         labels[i + 1] == value || down[-1] == value || down[0] == value || down[1] == value;
#endif
}

// The 8-neighbourhood in ImageNeighbors' order (the same visits), the callback inlined once for
// pixels off the border.
template <class F>
inline void ForEachNeighbor(const ImageNeighbors& nb, std::uint32_t i, bool interior, F&& f) {
  if (!interior) {
    nb(i, f);
    return;
  }
  const std::uint32_t w = nb.width;
  const std::uint32_t offset[8] = {-w - 1, -w, -w + 1, 0u - 1u, 1u, w - 1, w, w + 1};  // modulo 2³²
  for (std::uint32_t o : offset) f(i + o);
}

}  // namespace

void LabelCellPixels(const PointCloud& cloud, const CellLayout& layout, const GrowRule& rule,
                     const std::vector<Plane>& planes, CellGrowWorkspace::Buffers& b,
                     std::vector<std::uint32_t>& labels, std::vector<PlaneAccumulator>& moments) {
  const auto& points = cloud.points;
  const std::uint32_t cells = layout.count();
  b.cell_mode.assign(cells, kNoRegion);
  b.tentative.assign(points.size(), kUntested);
  b.stack.clear();
  b.flooded.clear();
  b.candidates.clear();
  auto gamma_at = [&](const Eigen::Vector3f& p) {
    return rule.noise_aware ? rule.k_gamma * rule.noise.Sigma((p.cast<double>() - rule.sensor).norm())
                            : rule.gamma;
  };
  // Direct cells and the nearest plane of every other pixel next to a region.
  for (std::uint32_t c = 0; c < cells; ++c) {
    std::uint32_t around[9];
    bool all_own = false;
    const int n = RegionsAround(layout, b.cell_region, c, around, all_own);
    if (n == 0) continue;
    const std::uint32_t own = b.cell_region[c];
    if (own != 0 && all_own && b.planar[c].clean) {
      b.cell_mode[c] = kDirect;
      moments[own - 1] += b.planar[c].moments;
      for (std::uint32_t v = layout.V0(c); v < layout.V1(c); ++v)
        LabelFreePixels(labels.data() + static_cast<std::size_t>(v) * layout.width, layout.U0(c),
                        layout.U1(c), own);
      continue;
    }
    b.cell_mode[c] = kPerPixel;
    std::uint64_t own_count = 0;
    const Plane* candidate[9];
    for (int k = 0; k < n; ++k) candidate[k] = &planes[around[k]];
    layout.ForEachPixel(c, [&](std::uint32_t i) {
      if (labels[i] != 0) return;
      b.tentative[i] = 0;
      const Eigen::Vector3d p = points[i].cast<double>();
      // The nearest plane, the first of equals (one candidate: its distance, unless not below ∞).
      double best = std::abs(candidate[0]->SignedDistance(p));
      std::uint32_t best_region = best < std::numeric_limits<double>::infinity() ? around[0] : 0u;
      if (best_region == 0) best = std::numeric_limits<double>::infinity();
      for (int k = 1; k < n; ++k) {
        const double d = std::abs(candidate[k]->SignedDistance(p));
        if (d < best) {
          best = d;
          best_region = around[k];
        }
      }
      if (!(best < gamma_at(points[i]))) return;
      if (best_region == own) {
        labels[i] = own;  // a pixel of its region's own planar cell
        ++own_count;
      } else {
        b.tentative[i] = best_region;
        b.candidates.push_back(i);
      }
    });
    if (own != 0 && own_count == b.planar[c].moments.count()) {
      b.cell_mode[c] = kWhole;
      moments[own - 1] += b.planar[c].moments;
    }
  }
  // δ-connectivity: a tentative pixel joins when next to a pixel of its region within δ; a flood
  // from the pixels that join, which also enters the cells next to no region (pixels there join
  // the region that reaches them when within γ of its plane: non-planar cells in the middle of a
  // noisy surface).
  const ImageNeighbors neighbors{layout.width, layout.height};
  const std::uint32_t width = layout.width, height = layout.height;
  auto interior = [&](std::uint32_t i) {
    const std::uint32_t u = i % width, v = i / width;
    return u > 0 && v > 0 && u + 1 < width && v + 1 < height;
  };
  auto joins = [&](std::uint32_t i) {
    const std::uint32_t want = b.tentative[i];
    const bool inside = interior(i);
    if (inside && !AnyNeighborIs(labels.data(), i, width, want)) return false;
    bool near = false;
    ForEachNeighbor(neighbors, i, inside, [&](std::uint32_t j) {
      near = near || (labels[j] == want && (points[j] - points[i]).squaredNorm() < rule.delta_sq);
    });
    return near;
  };
  // The pixels given a tentative region above, in the same order (cells ascending, raster order in
  // a cell): every other pixel of a kPerPixel cell is invalid, labelled or has tentative 0.
  for (std::uint32_t i : b.candidates) {
    if (labels[i] != 0 || !joins(i)) continue;
    labels[i] = b.tentative[i];
    b.stack.push_back(i);
  }
  while (!b.stack.empty()) {
    const std::uint32_t i = b.stack.back();
    b.stack.pop_back();
    const std::uint32_t l = labels[i];
    const bool inside = interior(i);
    // No free neighbour: nothing below would change (labels only go from 0 to a region).
    if (inside && !AnyNeighborIs(labels.data(), i, width, 0)) continue;
    ForEachNeighbor(neighbors, i, inside, [&](std::uint32_t j) {
      if (labels[j] != 0) return;
      const std::uint32_t t = b.tentative[j];
      if (t != l && t != kUntested) return;
      if (!((points[j] - points[i]).squaredNorm() < rule.delta_sq)) return;
      if (t == kUntested) {
        b.tentative[j] = 0;  // tested once, by the first region that reaches it
        if (!(std::abs(planes[l].SignedDistance(points[j].cast<double>())) < gamma_at(points[j]))) return;
        b.flooded.push_back(j);  // a pixel of a kNoRegion cell (kDirect cells label all their free pixels)
      }
      labels[j] = l;
      b.stack.push_back(j);
    });
  }
  for (std::uint32_t j : b.flooded)
    b.cell_mode[((j / layout.width) / layout.size) * layout.cols + (j % layout.width) / layout.size] =
        kFlooded;
  // The moments of the pixels labelled one by one (kNoRegion cells the flood did not enter have none).
  for (std::uint32_t c = 0; c < cells; ++c) {
    if (b.cell_mode[c] != kPerPixel && b.cell_mode[c] != kFlooded) continue;
    layout.ForEachPixel(c, [&](std::uint32_t i) {
      const std::uint32_t l = labels[i];
      if (l != 0 && l != kInvalidLabel) moments[l - 1].Add(points[i].cast<double>());
    });
  }
}

}  // namespace facet::detail
