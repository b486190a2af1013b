// The per-pixel ray table of projective ICP association (projective.hpp, RayTable).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "projective.hpp"

namespace facet::registration::detail {

RayTable BuildRayTable(const PointCloud& target, const CameraFit& camera) {
  RayTable t;
  const int w = static_cast<int>(target.width), h = static_cast<int>(target.height);
  if (!target.organized() ||
      static_cast<std::size_t>(w) * static_cast<std::size_t>(h) != target.points.size()) {
    t.reason = "the target is not organized";
    return t;
  }
  if (!(camera.status == CameraFitStatus::kFitted || camera.status == CameraFitStatus::kGiven ||
        camera.status == CameraFitStatus::kResidualTooLarge)) {
    t.reason = std::string("no camera model to correct (") + ToString(camera.status) + ")";
    return t;
  }
  const Eigen::Matrix3d R = camera.T_frame_camera.rotation.toRotationMatrix().transpose();
  const Eigen::Vector3d& origin = camera.T_frame_camera.translation;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::size_t n = target.points.size();
  // The model's pixel of every valid point (NaN: invalid, behind the camera), and its offset.
  std::vector<Eigen::Vector2d> model(n, Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
  std::vector<Eigen::Vector2f> raw(n, Eigen::Vector2f(nan, nan));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!target.IsValid(i)) continue;
      const Eigen::Vector3d q = R * (target.points[i].cast<double>() - origin);
      if (!(q.z() > 0.0)) continue;
      camera.Project(q, model[i].x(), model[i].y());
      const Eigen::Vector2f r(static_cast<float>(u - model[i].x()), static_cast<float>(v - model[i].y()));
      if (r.allFinite()) raw[i] = r;
    }
  // Kept: offsets within kRayTableOutlierPx of their 3×3 neighbours' median (3 or more neighbours).
  t.offset.assign(n, Eigen::Vector2f(nan, nan));
  std::vector<std::size_t> queue;
  queue.reserve(n);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!raw[i].allFinite()) continue;
      std::array<float, 8> xs{}, ys{};
      int m = 0;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du, vv = v + dv;
          if ((du == 0 && dv == 0) || uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
          const Eigen::Vector2f& o = raw[static_cast<std::size_t>(vv) * w + uu];
          if (!o.allFinite()) continue;
          xs[static_cast<std::size_t>(m)] = o.x(), ys[static_cast<std::size_t>(m)] = o.y();
          ++m;
        }
      if (m >= 3) {
        const auto mid = static_cast<std::ptrdiff_t>(m / 2);
        std::nth_element(xs.begin(), xs.begin() + mid, xs.begin() + m);
        std::nth_element(ys.begin(), ys.begin() + mid, ys.begin() + m);
        if (!(std::abs(raw[i].x() - xs[static_cast<std::size_t>(mid)]) <= kRayTableOutlierPx &&
              std::abs(raw[i].y() - ys[static_cast<std::size_t>(mid)]) <= kRayTableOutlierPx)) {
          ++t.replaced;
          continue;
        }
      }
      t.offset[i] = raw[i];
      queue.push_back(i);
    }
  if (queue.empty()) {
    t.offset.clear();
    t.reason = "no valid pixel for a ray table";
    return t;
  }
  // Every other pixel takes the offset of its nearest kept one (breadth first over 8-neighbours).
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t i = queue[head];
    const int u = static_cast<int>(i % static_cast<std::size_t>(w)),
              v = static_cast<int>(i / static_cast<std::size_t>(w));
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
        if (t.offset[j].allFinite()) continue;
        t.offset[j] = t.offset[i];
        queue.push_back(j);
      }
  }
  for (const Eigen::Vector2f& o : t.offset)
    t.reach_px = std::max({t.reach_px, std::abs(o.x()), std::abs(o.y())});
  // The check: every valid pixel's own point, through the model and the table, back to its pixel.
  std::vector<double> error;
  error.reserve(n);
  const double reach = t.reach_px + 1.5;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      Eigen::Vector2d p = model[static_cast<std::size_t>(v) * w + u];
      if (!p.allFinite()) continue;
      if (!(p.x() > -reach && p.x() < w - 1 + reach && p.y() > -reach && p.y() < h - 1 + reach)) {
        error.push_back(std::numeric_limits<double>::infinity());
        continue;
      }
      t.Correct(w, h, p.x(), p.y());
      error.push_back(std::hypot(p.x() - u, p.y() - v));
    }
  if (error.empty()) {
    t.offset.clear();
    t.reason = "no valid pixel in front of the camera";
    return t;
  }
  const auto k = static_cast<std::ptrdiff_t>(error.size() * 9 / 10);
  std::nth_element(error.begin(), error.begin() + k, error.end());
  t.p90_px = error[static_cast<std::size_t>(k)];
  if (!(t.p90_px <= kMaxPinholeRmsPx)) {
    t.offset.clear();
    t.reason = "the ray table returns 90 % of the pixels only within " + std::to_string(t.p90_px) +
               " px, more than " + std::to_string(kMaxPinholeRmsPx) + ": not a central projection";
    return t;
  }
  t.ok = true;
  return t;
}

}  // namespace facet::registration::detail
