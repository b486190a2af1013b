// The cell grower's per-pixel labels (step 5 of cell_growing.hpp): pixels of planar cells inside
// a region take its label directly; the pixels of border and non-planar cells next to regions
// take the nearest plane within γ when δ-connected to that region's pixels.
#include <cmath>
#include <limits>

#include "detail/cell_layout.hpp"
#include "detail/neighborhoods.hpp"

namespace facet::detail {

namespace {

enum CellMode : std::uint8_t { kNoRegion = 0, kDirect = 1, kPerPixel = 2 };

// The distinct region ids of cell c and its 8 neighbouring cells; returns how many (<= 9).
int RegionsAround(const CellLayout& L, const std::vector<std::uint32_t>& cell_region, std::uint32_t c,
                  std::uint32_t (&out)[9], bool& all_own) {
  const std::uint32_t own = cell_region[c];
  const auto cu = static_cast<int>(c % L.cols), cv = static_cast<int>(c / L.cols);
  int n = 0;
  all_own = true;
  if (own != 0) out[n++] = own;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const int u = cu + du, v = cv + dv;
      if ((du == 0 && dv == 0) || u < 0 || v < 0 || u >= static_cast<int>(L.cols) || v >= static_cast<int>(L.rows))
        continue;
      const std::uint32_t r = cell_region[static_cast<std::uint32_t>(v) * L.cols + static_cast<std::uint32_t>(u)];
      if (r != own) all_own = false;
      if (r == 0) continue;
      bool seen = false;
      for (int k = 0; k < n; ++k) seen = seen || out[k] == r;
      if (!seen) out[n++] = r;
    }
  return n;
}

}  // namespace

void LabelCellPixels(const PointCloud& cloud, const CellLayout& layout, const GrowRule& rule,
                     const std::vector<Plane>& planes, CellGrowWorkspace::Buffers& b,
                     std::vector<std::uint32_t>& labels, std::vector<PlaneAccumulator>& moments) {
  const auto& points = cloud.points;
  const std::uint32_t cells = layout.count();
  b.cell_mode.assign(cells, kNoRegion);
  b.tentative.assign(points.size(), 0);
  b.stack.clear();
  auto gamma_at = [&](const Eigen::Vector3f& p) {
    return rule.noise_aware ? rule.k_gamma * rule.noise.Sigma((p.cast<double>() - rule.sensor).norm()) : rule.gamma;
  };
  // Direct cells and the nearest plane of every other pixel next to a region.
  for (std::uint32_t c = 0; c < cells; ++c) {
    std::uint32_t around[9];
    bool all_own = false;
    const int n = RegionsAround(layout, b.cell_region, c, around, all_own);
    if (n == 0) continue;
    const std::uint32_t own = b.cell_region[c];
    if (own != 0 && all_own) {
      b.cell_mode[c] = kDirect;
      moments[own - 1] += b.planar[c].moments;
      layout.ForEachPixel(c, [&](std::uint32_t i) {
        if (labels[i] == 0) labels[i] = own;
      });
      continue;
    }
    b.cell_mode[c] = kPerPixel;
    layout.ForEachPixel(c, [&](std::uint32_t i) {
      if (labels[i] != 0) return;
      const Eigen::Vector3d p = points[i].cast<double>();
      double best = std::numeric_limits<double>::infinity();
      std::uint32_t best_region = 0;
      for (int k = 0; k < n; ++k) {
        const double d = std::abs(planes[around[k]].SignedDistance(p));
        if (d < best) {
          best = d;
          best_region = around[k];
        }
      }
      if (!(best < gamma_at(points[i]))) return;
      if (best_region == own)
        labels[i] = own;  // a pixel of the region's own planar cell (no δ discontinuity inside it)
      else
        b.tentative[i] = best_region;
    });
  }
  // δ-connectivity: a tentative pixel joins when next to a pixel of its region within δ; a flood
  // from the pixels that join.
  const ImageNeighbors neighbors{layout.width, layout.height};
  auto joins = [&](std::uint32_t i) {
    const std::uint32_t want = b.tentative[i];
    bool near = false;
    neighbors(i, [&](std::uint32_t j) {
      near = near || (labels[j] == want && (points[j] - points[i]).squaredNorm() < rule.delta_sq);
    });
    return near;
  };
  for (std::uint32_t c = 0; c < cells; ++c) {
    if (b.cell_mode[c] != kPerPixel) continue;
    layout.ForEachPixel(c, [&](std::uint32_t i) {
      if (labels[i] != 0 || b.tentative[i] == 0 || !joins(i)) return;
      labels[i] = b.tentative[i];
      b.stack.push_back(i);
    });
  }
  while (!b.stack.empty()) {
    const std::uint32_t i = b.stack.back();
    b.stack.pop_back();
    neighbors(i, [&](std::uint32_t j) {
      if (labels[j] != 0 || b.tentative[j] != labels[i]) return;
      if (!((points[j] - points[i]).squaredNorm() < rule.delta_sq)) return;
      labels[j] = labels[i];
      b.stack.push_back(j);
    });
  }
  // The moments of the pixels labelled one by one.
  for (std::uint32_t c = 0; c < cells; ++c) {
    if (b.cell_mode[c] != kPerPixel) continue;
    layout.ForEachPixel(c, [&](std::uint32_t i) {
      const std::uint32_t l = labels[i];
      if (l != 0 && l != kInvalidLabel) moments[l - 1].Add(points[i].cast<double>());
    });
  }
}

}  // namespace facet::detail
