#include "facet/core/intrinsics_estimation.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace facet {
namespace {

/// Least squares of y = a·x + b; returns (a, b, rms) or nothing when x has no spread.
struct LineFit {
  double a = 0, b = 0, rms = 0;
};
std::optional<LineFit> FitLine(double n, double sx, double sy, double sxx, double sxy, double syy) {
  const double det = n * sxx - sx * sx;
  if (!(det > 1e-12 * n * n)) return std::nullopt;
  LineFit f;
  f.a = (n * sxy - sx * sy) / det;
  f.b = (sy - f.a * sx) / n;
  // Σ(y − a x − b)² expanded in the sums.
  const double sse = syy + f.a * f.a * sxx + n * f.b * f.b - 2 * f.a * sxy - 2 * f.b * sy + 2 * f.a * f.b * sx;
  f.rms = std::sqrt(std::max(0.0, sse) / n);
  return f;
}

}  // namespace

std::optional<PinholeEstimate> EstimatePinholeIntrinsics(const PointCloud& cloud,
                                                         const PinholeEstimationConfig& config) {
  if (!cloud.organized()) return std::nullopt;
  double n = 0, su = 0, suu = 0, sx = 0, sxx = 0, sxu = 0, sv = 0, svv = 0, sy = 0, syy = 0, syv = 0;
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const std::size_t i = cloud.Index(u, v);
      if (!cloud.IsValid(i) || !(cloud.points[i].z() > 0.0f)) continue;
      const double x = cloud.points[i].x() / static_cast<double>(cloud.points[i].z());
      const double y = cloud.points[i].y() / static_cast<double>(cloud.points[i].z());
      n += 1;
      sx += x, sxx += x * x, su += u, suu += double(u) * u, sxu += x * u;
      sy += y, syy += y * y, sv += v, svv += double(v) * v, syv += y * v;
    }
  if (n < static_cast<double>(std::max<std::size_t>(config.min_points, 3))) return std::nullopt;
  const auto fu = FitLine(n, sx, su, sxx, sxu, suu);
  const auto fv = FitLine(n, sy, sv, syy, syv, svv);
  if (!fu || !fv || !(fu->a > 0) || !(fv->a > 0)) return std::nullopt;
  PinholeEstimate e;
  e.intrinsics.width = cloud.width;
  e.intrinsics.height = cloud.height;
  e.intrinsics.fx = fu->a;
  e.intrinsics.cx = fu->b;
  e.intrinsics.fy = fv->a;
  e.intrinsics.cy = fv->b;
  e.rms_px = std::sqrt(0.5 * (fu->rms * fu->rms + fv->rms * fv->rms));
  e.points = static_cast<std::size_t>(n);
  if (!(e.rms_px <= config.max_rms_px)) return std::nullopt;
  return e;
}

}  // namespace facet
