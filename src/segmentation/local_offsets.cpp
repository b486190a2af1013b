// The local-offset test after growing: a windowed z-test of each region's residuals against its
// own plane (LocalOffsetConfig). docs/planes.md, "Table faces, session 17".
#include "detail/local_offsets.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "detail/refine.hpp"

namespace facet {

void Validate(const LocalOffsetConfig& c) {
  if (c.window_px < 3 || c.window_px > 15 || c.window_px % 2 == 0)
    throw std::invalid_argument("LocalOffsetConfig.window_px must be odd and in 3..15, got " +
                                std::to_string(c.window_px));
  if (!(c.alpha > 0.0 && c.alpha < 1.0))
    throw std::invalid_argument("LocalOffsetConfig.alpha must be in (0, 1), got " + std::to_string(c.alpha));
}

}  // namespace facet

namespace facet::detail {

double BonferroniQuantile(double alpha, std::size_t n) {
  // P(|Z| > z) = erfc(z / √2) decreases in z: bisection to the double's resolution.
  const double target = alpha / static_cast<double>(std::max<std::size_t>(n, 1));
  double lo = 0.0, hi = 40.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

constexpr double kMedianAbsNormal = 0.6744897501960817;  // Φ⁻¹(3/4): median |Z| of N(0, 1)

// Per pixel of a tested region: s = signed residual to its plane [m], var = σ_j² [m²].
struct OffsetResiduals {
  std::vector<float> s, var;
  std::vector<double> scale;  ///< per region (0-based): c, 0 = not tested
};

// The region scale c = median |s / σ| / Φ⁻¹(3/4) (1.4826 · MAD about the plane).
void FillResiduals(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                   const std::vector<PlaneAccumulator>& regions, const std::vector<Plane>& planes,
                   const std::vector<std::uint8_t>& tested, const GrowRule& rule, OffsetResiduals& out) {
  const std::size_t n = cloud.size();
  out.s.assign(n, 0.0f);
  out.var.assign(n, 0.0f);
  std::vector<std::size_t> start(regions.size() + 1, 0);  // counting sort of |s/σ| by region
  for (std::uint32_t l : labels)
    if (l != 0 && l != kInvalidLabel && tested[l - 1]) ++start[l];
  for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
  std::vector<float> t(start.back());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t l = labels[i];
    if (l == 0 || l == kInvalidLabel || !tested[l - 1]) continue;
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    const Eigen::Vector3d ray = p - rule.sensor;
    const double range = ray.norm();
    const Plane& plane = planes[l - 1];
    const double cosine = range > 0.0 ? std::abs(plane.normal.dot(ray)) / range : 1.0;
    // A point at the sensor origin under a model with σ(0) = 0 would divide by zero: 1 nm floor.
    const double sigma = std::max(rule.noise.Sigma(range) * std::max(cosine, kMinRayCosine), 1e-9);
    const double s = plane.SignedDistance(p);
    out.s[i] = static_cast<float>(s);
    out.var[i] = static_cast<float>(sigma * sigma);
    t[fill[l - 1]++] = static_cast<float>(std::abs(s) / sigma);
  }
  out.scale.assign(regions.size(), 0.0);
  for (std::size_t k = 0; k < regions.size(); ++k) {
    if (!tested[k] || start[k + 1] == start[k]) continue;
    auto* b = t.data() + start[k];
    auto* e = t.data() + start[k + 1];
    auto* mid = b + (e - b) / 2;
    std::nth_element(b, mid, e);
    out.scale[k] = static_cast<double>(*mid) / kMedianAbsNormal;
  }
}

// median |value| / Φ⁻¹(3/4) over the finite values (0: none): σ for N(0, σ²) data.
double RobustSpread(const std::vector<float>& value) {
  std::vector<float> a;
  for (float x : value)
    if (std::isfinite(x)) a.push_back(std::abs(x));
  if (a.empty()) return 0.0;
  auto mid = a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2);
  std::nth_element(a.begin(), mid, a.end());
  return static_cast<double>(*mid) / kMedianAbsNormal;
}

}  // namespace

void ReleaseLocalOffsets(const PointCloud& cloud, std::vector<std::uint32_t>& labels,
                         std::vector<PlaneAccumulator>& regions, const GrowRule& rule,
                         const LocalOffsetConfig& config, std::size_t min_points,
                         std::vector<ReleasedPoint>& released) {
  if (!config.enabled || !rule.noise_aware || !cloud.organized() || regions.empty()) return;
  const std::uint32_t W = cloud.width, H = cloud.height;
  const int half = static_cast<int>(config.window_px / 2);
  std::vector<Plane> planes(regions.size());
  std::vector<std::uint8_t> tested(regions.size(), 0);
  std::size_t n_tested = 0;
  for (std::size_t k = 0; k < regions.size(); ++k) {
    const PlaneFit fit = regions[k].Fit();
    if (!fit.valid || regions[k].count() <= 2 * min_points) continue;
    planes[k] = fit.plane;
    tested[k] = 1;
    n_tested += regions[k].count();
  }
  if (n_tested == 0) return;
  OffsetResiduals res;
  FillResiduals(cloud, labels, regions, planes, tested, rule, res);
  const double z = BonferroniQuantile(config.alpha, n_tested);
  // Z_i of every tested pixel (NaN elsewhere), from the window's pixels of the same region. A
  // window without a second plane label (most of them) takes its sums from integral images (s and
  // σ² are 0 off the tested regions); the others are summed pixel by pixel over the pixels of the
  // centre's label. "Without": no change of label between neighbours in the window, where a pixel
  // on no plane carries the plane label last seen to its left in the row (0 if none), so that a
  // hole between two planes is no way around the test; a change at a hole is only conservative.
  std::vector<std::uint32_t> carried(cloud.size());
  for (std::uint32_t v = 0; v < H; ++v) {
    std::uint32_t carry = 0;
    for (std::uint32_t u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      if (labels[i] != 0 && labels[i] != kInvalidLabel) carry = labels[i];
      carried[i] = carry;
    }
  }
  const std::size_t W1 = static_cast<std::size_t>(W) + 1;
  std::vector<double> sum_s(W1 * (H + 1), 0.0), sum_var(W1 * (H + 1), 0.0);
  std::vector<std::uint32_t> cuts_u(W1 * (H + 1), 0),
      cuts_v(W1 * (H + 1), 0);  // label changes to the right / below
  for (std::uint32_t v = 0; v < H; ++v)
    for (std::uint32_t u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u, o = (v + 1) * W1 + u + 1;
      const std::uint32_t cu = u + 1 < W && carried[i + 1] != carried[i];
      const std::uint32_t cv = v + 1 < H && carried[i + W] != carried[i];
      sum_s[o] = res.s[i] + sum_s[o - 1] + sum_s[o - W1] - sum_s[o - W1 - 1];
      sum_var[o] = res.var[i] + sum_var[o - 1] + sum_var[o - W1] - sum_var[o - W1 - 1];
      cuts_u[o] = cu + cuts_u[o - 1] + cuts_u[o - W1] - cuts_u[o - W1 - 1];
      cuts_v[o] = cv + cuts_v[o - 1] + cuts_v[o - W1] - cuts_v[o - W1 - 1];
    }
  // Σ over pixels u0..u1, v0..v1 (inclusive) of an integral image.
  auto box = [&](const auto& integral, std::uint32_t u0, std::uint32_t u1, std::uint32_t v0,
                 std::uint32_t v1) {
    return integral[(v1 + 1) * W1 + u1 + 1] - integral[v0 * W1 + u1 + 1] - integral[(v1 + 1) * W1 + u0] +
           integral[v0 * W1 + u0];
  };
  std::vector<float> zscore(cloud.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::uint32_t v = 0; v < H; ++v) {
    const std::uint32_t v0 = v >= static_cast<std::uint32_t>(half) ? v - half : 0;
    const std::uint32_t v1 = std::min(H - 1, v + half);
    for (std::uint32_t u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const std::uint32_t l = labels[i];
      if (l == 0 || l == kInvalidLabel || !tested[l - 1] || !(res.scale[l - 1] > 0.0)) continue;
      const std::uint32_t u0 = u >= static_cast<std::uint32_t>(half) ? u - half : 0;
      const std::uint32_t u1 = std::min(W - 1, u + half);
      double sum = 0.0, var = 0.0;
      const bool one_label = (u1 == u0 || box(cuts_u, u0, u1 - 1, v0, v1) == 0) &&
                             (v1 == v0 || box(cuts_v, u0, u1, v0, v1 - 1) == 0);
      if (one_label) {
        sum = box(sum_s, u0, u1, v0, v1);
        var = box(sum_var, u0, u1, v0, v1);
      } else {
        for (std::uint32_t vv = v0; vv <= v1; ++vv) {
          const std::size_t row = static_cast<std::size_t>(vv) * W;
          for (std::uint32_t uu = u0; uu <= u1; ++uu)
            if (labels[row + uu] == l) {
              sum += res.s[row + uu];
              var += res.var[row + uu];
            }
        }
      }
      zscore[i] = static_cast<float>(sum / (res.scale[l - 1] * std::sqrt(var)));
    }
  }
  // The empirical null (Efron 2004), over every test of the frame: where the residuals are
  // correlated in space (a real sensor's low-frequency depth distortion, surfaces not quite
  // planar) the bulk of the Z spreads wider than N(0, 1); its robust spread s_Z = median |Z| /
  // Φ⁻¹(3/4), at least 1, scales z_α. Pooled over the frame (a property of the sensor, not of a
  // region): a region that holds two surfaces would otherwise widen its own null.
  const double bound = z * std::max(1.0, RobustSpread(zscore));
  std::vector<std::int8_t> flag(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float zi = zscore[i];
    flag[i] = zi > bound ? 1 : (zi < -bound ? -1 : 0);  // NaN: 0
  }
  // Connected parts of one sign and one region (8-neighbourhood, within δ); those of more than
  // min_points points are released.
  const ImageNeighbors neighbors{W, H};
  std::vector<std::uint8_t> seen(cloud.size(), 0);
  std::vector<std::uint32_t> part;
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    if (flag[i] == 0 || seen[i]) continue;
    const std::uint32_t l = labels[i];
    const std::int8_t sign = flag[i];
    part.clear();
    part.push_back(i);
    seen[i] = 1;
    for (std::size_t head = 0; head < part.size(); ++head) {
      const std::uint32_t a = part[head];
      neighbors(a, [&](std::uint32_t b) {
        if (seen[b] || flag[b] != sign || labels[b] != l) return;
        if (!((cloud.points[b] - cloud.points[a]).squaredNorm() < rule.delta_sq)) return;
        seen[b] = 1;
        part.push_back(b);
      });
    }
    if (part.size() <= min_points) continue;
    for (std::uint32_t a : part) {
      regions[l - 1].Remove(cloud.points[a].cast<double>());
      labels[a] = 0;
      released.push_back({a, l});
    }
  }
}

std::size_t ReturnUnclaimed(const PointCloud& cloud, std::vector<std::uint32_t>& labels,
                            std::vector<PlaneAccumulator>& regions,
                            const std::vector<ReleasedPoint>& released) {
  std::size_t returned = 0;
  for (const ReleasedPoint& r : released) {
    if (labels[r.index] != 0) continue;
    labels[r.index] = r.owner;
    regions[r.owner - 1].Add(cloud.points[r.index].cast<double>());
    ++returned;
  }
  return returned;
}

}  // namespace facet::detail
