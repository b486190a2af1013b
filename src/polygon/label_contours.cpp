// Marching squares over a label grid (detail/label_contours.hpp).
#include <array>

#include "detail/label_contours.hpp"

namespace facet::polygon::detail {
namespace {

// Corner k of cell (i, j): c0 = (i, j), c1 = (i+1, j), c2 = (i+1, j+1), c3 = (i, j+1). Edge k of
// the cell lies between corners k and k+1; entering through edge k, corner k is the region pixel.
constexpr std::array<int, 4> kCornerDu{0, 1, 1, 0};
constexpr std::array<int, 4> kCornerDv{0, 0, 1, 1};
constexpr std::array<int, 4> kDirDu{1, 0, -1, 0};
constexpr std::array<int, 4> kDirDv{0, 1, 0, -1};

class Grid {
 public:
  Grid(const std::vector<std::uint32_t>& labels, std::uint32_t width, std::uint32_t height)
      : labels_(labels), w_(static_cast<int>(width)), h_(static_cast<int>(height)) {}
  std::uint32_t At(int u, int v) const {
    if (u < 0 || v < 0 || u >= w_ || v >= h_) return 0;
    return labels_[static_cast<std::size_t>(v) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(u)];
  }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  const std::vector<std::uint32_t>& labels_;
  int w_, h_;
};

ContourRing Walk(const Grid& grid, std::uint32_t label, int i0, int j0, int k0, std::vector<std::uint8_t>& visited) {
  ContourRing ring;
  ring.label = label;
  int i = i0, j = j0, k = k0;
  long long twice_area_x4 = 0;  // shoelace on doubled coordinates
  long long first_x = 0, first_y = 0, prev_x = 0, prev_y = 0;
  bool first = true;
  do {
    const int fu = i + kCornerDu[k], fv = j + kCornerDv[k];
    const auto pixel = static_cast<std::uint32_t>(fv * grid.width() + fu);
    ring.vertices.push_back({pixel, static_cast<std::uint8_t>(k)});
    visited[static_cast<std::size_t>(pixel) * 4 + static_cast<std::size_t>(k)] = 1;
    const long long x = 2LL * fu + kDirDu[k], y = 2LL * fv + kDirDv[k];
    if (first) {
      first_x = x;
      first_y = y;
      first = false;
    } else {
      twice_area_x4 += prev_x * y - prev_y * x;
    }
    prev_x = x;
    prev_y = y;
    auto bg = [&](int c) { return grid.At(i + kCornerDu[c & 3], j + kCornerDv[c & 3]) != label; };
    const int exit = bg(k + 3) ? (k + 3) & 3 : bg(k + 2) ? (k + 2) & 3 : (k + 1) & 3;
    switch (exit) {
      case 0: --j; break;
      case 1: ++i; break;
      case 2: ++j; break;
      default: --i; break;
    }
    k = (exit + 2) & 3;
  } while (!(i == i0 && j == j0 && k == k0));
  twice_area_x4 += prev_x * first_y - prev_y * first_x;
  ring.signed_area_px = static_cast<double>(twice_area_x4) / 8.0;
  return ring;
}

}  // namespace

std::vector<ContourRing> TraceLabelContours(const std::vector<std::uint32_t>& labels, std::uint32_t width,
                                            std::uint32_t height) {
  const Grid grid(labels, width, height);
  std::vector<std::uint8_t> visited(static_cast<std::size_t>(width) * height * 4, 0);
  std::vector<ContourRing> rings;
  // Every ring has a vertex between two horizontal neighbours: scan those pairs, −1 ≤ u < W.
  for (int v = 0; v < grid.height(); ++v) {
    std::uint32_t left = 0;
    for (int u = -1; u < grid.width(); ++u) {
      const std::uint32_t right = grid.At(u + 1, v);
      if (left != right) {
        if (left != 0 && !visited[(static_cast<std::size_t>(v) * width + static_cast<std::size_t>(u)) * 4 + 0])
          rings.push_back(Walk(grid, left, u, v, 0, visited));  // F = (u, v), entering edge 0 of cell (u, v)
        if (right != 0 && !visited[(static_cast<std::size_t>(v) * width + static_cast<std::size_t>(u + 1)) * 4 + 2])
          rings.push_back(Walk(grid, right, u, v - 1, 2, visited));  // F = (u+1, v), edge 2 of cell (u, v−1)
      }
      left = right;
    }
  }
  return rings;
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
