#include "facet/core/intrinsics_estimation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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
  struct Sample {
    double u, v, x, y;
  };
  std::vector<Sample> samples;
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const std::size_t i = cloud.Index(u, v);
      if (!cloud.IsValid(i) || !(cloud.points[i].z() > 0.0f)) continue;
      const double z = cloud.points[i].z();
      samples.push_back({double(u), double(v), cloud.points[i].x() / z, cloud.points[i].y() / z});
    }
  const std::size_t needed = std::max<std::size_t>(config.min_points, 3);
  if (samples.size() < needed) return std::nullopt;
  // A robust start, then least squares on the points within max(1 px, 3 × the median residual)
  // of the previous fit, twice: a few points with garbage coordinates (a ToF camera's near-zero
  // depths) would otherwise decide the fit. At least 90 % of the points must remain. The start:
  // fx = median of 1 / (x(u+1, v) − x(u, v)) over horizontal neighbours, cx = median of u − fx·x
  // (the same for fy, cy).
  auto median = [](std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::vector<double> inv_dx, inv_dy;
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const std::size_t i = cloud.Index(u, v);
      if (!cloud.IsValid(i) || !(cloud.points[i].z() > 0.0f)) continue;
      const auto& p = cloud.points[i];
      if (u + 1 < cloud.width) {
        const auto& q = cloud.points[cloud.Index(u + 1, v)];
        if (q.allFinite() && q.z() > 0.0f) inv_dx.push_back(1.0 / (q.x() / double(q.z()) - p.x() / double(p.z())));
      }
      if (v + 1 < cloud.height) {
        const auto& q = cloud.points[cloud.Index(u, v + 1)];
        if (q.allFinite() && q.z() > 0.0f) inv_dy.push_back(1.0 / (q.y() / double(q.z()) - p.y() / double(p.z())));
      }
    }
  LineFit start_u, start_v;
  start_u.a = median(inv_dx);
  start_v.a = median(inv_dy);
  if (!(start_u.a > 0.0) || !(start_v.a > 0.0)) return std::nullopt;
  {
    std::vector<double> bu, bv;
    for (const Sample& p : samples) {
      bu.push_back(p.u - start_u.a * p.x);
      bv.push_back(p.v - start_v.a * p.y);
    }
    start_u.b = median(bu);
    start_v.b = median(bv);
  }
  std::optional<LineFit> fu = start_u, fv = start_v;
  std::vector<std::uint8_t> use(samples.size(), 1);
  std::size_t used = 0;
  for (int round = 0; round < 3; ++round) {
    std::vector<double> residual(samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const Sample& p = samples[k];
      residual[k] = std::max(std::abs(p.u - (fu->a * p.x + fu->b)), std::abs(p.v - (fv->a * p.y + fv->b)));
    }
    const double limit = std::max(1.0, 3.0 * median(residual));
    for (std::size_t k = 0; k < samples.size(); ++k) use[k] = residual[k] <= limit ? 1 : 0;
    double n = 0, su = 0, suu = 0, sx = 0, sxx = 0, sxu = 0, sv = 0, svv = 0, sy = 0, syy = 0, syv = 0;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      if (!use[k]) continue;
      const Sample& p = samples[k];
      n += 1;
      sx += p.x, sxx += p.x * p.x, su += p.u, suu += p.u * p.u, sxu += p.x * p.u;
      sy += p.y, syy += p.y * p.y, sv += p.v, svv += p.v * p.v, syv += p.y * p.v;
    }
    used = static_cast<std::size_t>(n);
    if (used < needed || 10 * used < 9 * samples.size()) return std::nullopt;
    fu = FitLine(n, sx, su, sxx, sxu, suu);
    fv = FitLine(n, sy, sv, syy, syv, svv);
    if (!fu || !fv || !(fu->a > 0) || !(fv->a > 0)) return std::nullopt;
  }
  PinholeEstimate e;
  e.intrinsics.width = cloud.width;
  e.intrinsics.height = cloud.height;
  e.intrinsics.fx = fu->a;
  e.intrinsics.cx = fu->b;
  e.intrinsics.fy = fv->a;
  e.intrinsics.cy = fv->b;
  e.rms_px = std::sqrt(0.5 * (fu->rms * fu->rms + fv->rms * fv->rms));
  e.points = used;
  if (!(e.rms_px <= config.max_rms_px)) return std::nullopt;
  return e;
}

}  // namespace facet
