// Exact squared Euclidean distance transform by lower envelopes of parabolas, one 1D pass per
// column then one per row (Felzenszwalb & Huttenlocher 2012, "Distance transforms of sampled
// functions"); written from the published algorithm.
#include <limits>
#include <vector>

#include "facet/scanmatch/likelihood_field.hpp"

namespace facet::scanmatch {
namespace {

constexpr double kFar = 1e20;

/// 1D transform of f (n samples) into d: d[q] = min_p (q − p)² + f[p].
void Transform1D(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v, std::vector<double>& z,
                 int n) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  const auto intersect = [&f](int q, int p) {
    return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
  };
  for (int q = 1; q < n; ++q) {
    double s = intersect(q, v[k]);
    while (s <= z[k]) {  // z[0] = −∞ ends the loop
      --k;
      s = intersect(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<double> SquaredDistanceTransform(const std::vector<unsigned char>& obstacle, int width, int height) {
  std::vector<double> grid(obstacle.size());
  for (std::size_t i = 0; i < obstacle.size(); ++i) grid[i] = obstacle[i] ? 0.0 : kFar;
  const int n = width > height ? width : height;
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int x = 0; x < width; ++x) {
    for (int y = 0; y < height; ++y) f[y] = grid[std::size_t(y) * width + x];
    Transform1D(f, d, v, z, height);
    for (int y = 0; y < height; ++y) grid[std::size_t(y) * width + x] = d[y];
  }
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) f[x] = grid[std::size_t(y) * width + x];
    Transform1D(f, d, v, z, width);
    for (int x = 0; x < width; ++x) grid[std::size_t(y) * width + x] = d[x];
  }
  return grid;
}

}  // namespace facet::scanmatch
