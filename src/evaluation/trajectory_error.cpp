#include "facet/evaluation/trajectory_error.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"

namespace facet::evaluation {

void Validate(const TrajectoryErrorConfig& config) {
  for (double l : config.segment_lengths_m)
    RequireConfig("TrajectoryErrorConfig", l > 0.0, "segment_lengths_m", l, "> 0");
  RequireConfig("TrajectoryErrorConfig", config.max_time_difference_s >= 0.0, "max_time_difference_s",
                config.max_time_difference_s, ">= 0");
}

namespace {

struct Pairs {
  std::vector<Pose3> est, ref;
  bool by_index = false;
};

Pairs Associate(const std::vector<io::StampedPose>& est, const std::vector<io::StampedPose>& ref, double tol,
                TrajectoryAssociation association) {
  Pairs p;
  bool same = est.size() == ref.size();
  if (association == TrajectoryAssociation::kAuto)
    for (std::size_t i = 0; same && i < est.size(); ++i) same = std::abs(est[i].time_s - ref[i].time_s) <= tol;
  if (association == TrajectoryAssociation::kIndex && !same) return p;
  if (same) {
    p.by_index = true;
    for (std::size_t i = 0; i < est.size(); ++i) {
      p.est.push_back(est[i].pose);
      p.ref.push_back(ref[i].pose);
    }
    return p;
  }
  std::vector<std::size_t> order(ref.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ref[a].time_s < ref[b].time_s; });
  for (const auto& e : est) {
    const auto it = std::lower_bound(order.begin(), order.end(), e.time_s,
                                     [&](std::size_t r, double t) { return ref[r].time_s < t; });
    double best = tol;
    std::size_t pick = ref.size();
    for (auto c = it == order.begin() ? it : it - 1; c != order.end() && c <= it; ++c) {
      const double d = std::abs(ref[*c].time_s - e.time_s);
      if (d <= best) {
        best = d;
        pick = *c;
      }
    }
    if (pick < ref.size()) {
      p.est.push_back(e.pose);
      p.ref.push_back(ref[pick].pose);
    }
  }
  return p;
}

}  // namespace

TrajectoryError EvaluateTrajectory(const std::vector<io::StampedPose>& est, const std::vector<io::StampedPose>& ref,
                                   const TrajectoryErrorConfig& config) {
  Validate(config);
  TrajectoryError out;
  if (config.association == TrajectoryAssociation::kIndex && est.size() != ref.size()) {
    out.status = TrajectoryErrorStatus::kLengthMismatch;
    return out;
  }
  const Pairs p = Associate(est, ref, config.max_time_difference_s, config.association);
  out.matched = p.est.size();
  out.by_index = p.by_index;
  if (out.matched < 2) return out;
  const auto n = Eigen::Index(out.matched);
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    src.col(i) = p.est[std::size_t(i)].translation;
    dst.col(i) = p.ref[std::size_t(i)].translation;
  }
  const Eigen::Matrix4d T =
      config.alignment == TrajectoryAlignment::kRigid ? Eigen::umeyama(src, dst, false) : Eigen::Matrix4d::Identity();
  const Eigen::Quaterniond R(Eigen::Matrix3d(T.topLeftCorner<3, 3>()));
  double sum = 0.0, sum2 = 0.0, rot2 = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d aligned = T.topLeftCorner<3, 3>() * src.col(i) + T.topRightCorner<3, 1>();
    const double e = (aligned - dst.col(i)).norm();
    sum += e;
    sum2 += e * e;
    out.ate_max_m = std::max(out.ate_max_m, e);
    const double r = (R * p.est[std::size_t(i)].rotation).angularDistance(p.ref[std::size_t(i)].rotation) *
                     180.0 / std::numbers::pi;
    rot2 += r * r;
    out.rotation_max_deg = std::max(out.rotation_max_deg, r);
  }
  out.ate_mean_m = sum / double(n);
  out.ate_rmse_m = std::sqrt(sum2 / double(n));
  out.rotation_rmse_deg = std::sqrt(rot2 / double(n));
  std::vector<double> travelled(out.matched, 0.0);
  for (std::size_t i = 1; i < out.matched; ++i)
    travelled[i] = travelled[i - 1] + (p.ref[i].translation - p.ref[i - 1].translation).norm();
  out.reference_length_m = travelled.back();
  for (double length : config.segment_lengths_m) {
    SegmentError s;
    s.length_m = length;
    double t_sum = 0.0, t_sum2 = 0.0, r_sum = 0.0, r_sum2 = 0.0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < out.matched; ++i) {
      j = std::max(j, i);
      while (j < out.matched && travelled[j] - travelled[i] < length) ++j;
      if (j == out.matched) break;
      const Pose3 d_ref = p.ref[i].Inverse() * p.ref[j];
      const Pose3 d_est = p.est[i].Inverse() * p.est[j];
      const double t = TranslationDistanceBetween(d_ref, d_est);
      const double r = RotationAngleBetween(d_ref, d_est) * 180.0 / std::numbers::pi;
      t_sum += t;
      t_sum2 += t * t;
      r_sum += r;
      r_sum2 += r * r;
      ++s.pairs;
    }
    if (s.pairs > 0) {
      const double m = double(s.pairs);
      s.translation_mean_m = t_sum / m;
      s.translation_rmse_m = std::sqrt(t_sum2 / m);
      s.rotation_mean_deg = r_sum / m;
      s.rotation_rmse_deg = std::sqrt(r_sum2 / m);
    }
    out.segments.push_back(s);
  }
  out.status = TrajectoryErrorStatus::kOk;
  return out;
}

}  // namespace facet::evaluation
