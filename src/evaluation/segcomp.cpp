#include "facet/evaluation/segcomp.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "facet/core/plane_accumulator.hpp"

namespace facet::evaluation {
namespace {

/// Dense region tables built from the per-point labels.
struct Tables {
  std::vector<std::uint32_t> machine_labels, truth_labels;  // dense index -> label
  std::vector<std::uint64_t> machine_size, truth_size;
  // overlaps[(m << 32) | n] = O_mn
  std::unordered_map<std::uint64_t, std::uint64_t> overlap;
  std::vector<std::vector<std::pair<std::size_t, std::uint64_t>>> by_truth;    // n -> (m, O)
  std::vector<std::vector<std::pair<std::size_t, std::uint64_t>>> by_machine;  // m -> (n, O)
};

std::size_t DenseIndex(std::uint32_t label, std::unordered_map<std::uint32_t, std::size_t>& map,
                       std::vector<std::uint32_t>& labels, std::vector<std::uint64_t>& sizes) {
  auto [it, inserted] = map.try_emplace(label, labels.size());
  if (inserted) {
    labels.push_back(label);
    sizes.push_back(0);
  }
  return it->second;
}

Tables BuildTables(const std::vector<std::uint32_t>& machine, const std::vector<std::uint32_t>& truth) {
  Tables t;
  std::unordered_map<std::uint32_t, std::size_t> mmap, nmap;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] == 0) continue;
    const std::size_t n = DenseIndex(truth[i], nmap, t.truth_labels, t.truth_size);
    ++t.truth_size[n];
    if (machine[i] == 0) continue;
    const std::size_t m = DenseIndex(machine[i], mmap, t.machine_labels, t.machine_size);
    ++t.machine_size[m];
    ++t.overlap[(static_cast<std::uint64_t>(m) << 32) | n];
  }
  t.by_truth.resize(t.truth_labels.size());
  t.by_machine.resize(t.machine_labels.size());
  // Deterministic order: sort the sparse overlaps by key.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> sorted(t.overlap.begin(), t.overlap.end());
  std::sort(sorted.begin(), sorted.end());
  for (const auto& [key, o] : sorted) {
    const auto m = static_cast<std::size_t>(key >> 32), n = static_cast<std::size_t>(key & 0xffffffffu);
    t.by_truth[n].emplace_back(m, o);
    t.by_machine[m].emplace_back(n, o);
  }
  return t;
}

SegCompResult Classify(const Tables& t, double tol) {
  SegCompResult r;
  r.tolerance = tol;
  r.truth_regions = t.truth_labels.size();
  r.machine_regions = t.machine_labels.size();
  std::vector<bool> m_done(t.machine_labels.size(), false), n_done(t.truth_labels.size(), false);
  const auto at_least = [tol](std::uint64_t overlap, std::uint64_t size) {
    return static_cast<double>(overlap) >= tol * static_cast<double>(size);
  };
  // 1. Correct detections.
  for (std::size_t n = 0; n < t.by_truth.size(); ++n)
    for (const auto& [m, o] : t.by_truth[n])
      if (!m_done[m] && !n_done[n] && at_least(o, t.machine_size[m]) && at_least(o, t.truth_size[n])) {
        m_done[m] = n_done[n] = true;
        r.correct_detections.push_back({t.machine_labels[m], t.truth_labels[n], o});
      }
  // 2. Over-segmentation: one truth region, several machine regions mostly inside it.
  for (std::size_t n = 0; n < t.by_truth.size(); ++n) {
    if (n_done[n]) continue;
    std::vector<std::size_t> parts;
    std::uint64_t sum = 0;
    for (const auto& [m, o] : t.by_truth[n])
      if (!m_done[m] && at_least(o, t.machine_size[m])) {
        parts.push_back(m);
        sum += o;
      }
    if (parts.size() >= 2 && at_least(sum, t.truth_size[n])) {
      n_done[n] = true;
      for (std::size_t m : parts) m_done[m] = true;
      ++r.over_segmented;
    }
  }
  // 3. Under-segmentation: one machine region covering several truth regions.
  for (std::size_t m = 0; m < t.by_machine.size(); ++m) {
    if (m_done[m]) continue;
    std::vector<std::size_t> parts;
    std::uint64_t sum = 0;
    for (const auto& [n, o] : t.by_machine[m])
      if (!n_done[n] && at_least(o, t.truth_size[n])) {
        parts.push_back(n);
        sum += o;
      }
    if (parts.size() >= 2 && at_least(sum, t.machine_size[m])) {
      m_done[m] = true;
      for (std::size_t n : parts) n_done[n] = true;
      ++r.under_segmented;
    }
  }
  // 4./5. Missed and noise.
  for (std::size_t n = 0; n < n_done.size(); ++n)
    if (!n_done[n]) r.missed_labels.push_back(t.truth_labels[n]);
  for (std::size_t m = 0; m < m_done.size(); ++m)
    if (!m_done[m]) r.noise_labels.push_back(t.machine_labels[m]);
  std::sort(r.missed_labels.begin(), r.missed_labels.end());
  std::sort(r.noise_labels.begin(), r.noise_labels.end());
  r.correct = r.correct_detections.size();
  r.missed = r.missed_labels.size();
  r.noise = r.noise_labels.size();
  return r;
}

/// Plane normal of the points with that label, facing the sensor; nullopt when degenerate.
std::map<std::uint32_t, Eigen::Vector3d> FitNormals(const std::vector<std::uint32_t>& labels,
                                                    const std::vector<std::uint32_t>& truth,
                                                    const PointCloud& cloud) {
  std::map<std::uint32_t, PlaneAccumulator> acc;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] != 0 && truth[i] != 0 && cloud.IsValid(i)) acc[labels[i]].Add(cloud.points[i].cast<double>());
  std::map<std::uint32_t, Eigen::Vector3d> normals;
  const Eigen::Vector3d viewpoint = cloud.sensor_pose.translation;
  for (const auto& [label, a] : acc) {
    const PlaneFit fit = a.Fit();
    if (fit.valid) normals[label] = fit.plane.FacingViewpoint(viewpoint).normal;
  }
  return normals;
}

void AngleMetric(const std::vector<std::uint32_t>& machine, const std::vector<std::uint32_t>& truth,
                 const PointCloud& cloud, const SegCompConfig& config, SegCompResult& r) {
  if (!cloud.organized() || cloud.size() != truth.size()) return;
  // Adjacency of ground-truth regions: 4-connected pixel pairs with different non-zero labels.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> touching;
  const auto visit = [&](std::size_t a, std::size_t b) {
    if (truth[a] != 0 && truth[b] != 0 && truth[a] != truth[b])
      ++touching[{std::min(truth[a], truth[b]), std::max(truth[a], truth[b])}];
  };
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const std::size_t i = cloud.Index(u, v);
      if (u + 1 < cloud.width) visit(i, i + 1);
      if (v + 1 < cloud.height) visit(i, i + cloud.width);
    }
  std::map<std::uint32_t, std::uint32_t> machine_of;  // truth label -> machine label
  for (const auto& c : r.correct_detections) machine_of[c.truth_label] = c.machine_label;
  const auto gt_normals = FitNormals(truth, truth, cloud);
  const auto ms_normals = FitNormals(machine, truth, cloud);
  std::vector<double> errors;
  for (const auto& [pair, count] : touching) {
    if (count < config.min_adjacent_pixels) continue;
    const auto a = machine_of.find(pair.first), b = machine_of.find(pair.second);
    if (a == machine_of.end() || b == machine_of.end()) continue;
    const auto ga = gt_normals.find(pair.first), gb = gt_normals.find(pair.second);
    const auto ma = ms_normals.find(a->second), mb = ms_normals.find(b->second);
    if (ga == gt_normals.end() || gb == gt_normals.end() || ma == ms_normals.end() || mb == ms_normals.end())
      continue;
    const auto angle = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
      return std::acos(std::clamp(x.dot(y), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    };
    errors.push_back(std::abs(angle(ga->second, gb->second) - angle(ma->second, mb->second)));
  }
  r.angle_pairs = errors.size();
  if (errors.empty()) return;
  double mean = 0.0;
  for (double e : errors) mean += e;
  mean /= static_cast<double>(errors.size());
  double var = 0.0;
  for (double e : errors) var += (e - mean) * (e - mean);
  r.angle_error_mean_deg = mean;
  r.angle_error_std_deg = std::sqrt(var / static_cast<double>(errors.size()));
}

}  // namespace

void Validate(const SegCompConfig& config) {
  if (!(config.tolerance > 0.5 && config.tolerance <= 1.0))
    throw std::invalid_argument("SegCompConfig.tolerance = " + std::to_string(config.tolerance) +
                                " must lie in (0.5, 1]");
  if (config.min_adjacent_pixels == 0) throw std::invalid_argument("SegCompConfig.min_adjacent_pixels must be >= 1");
}

SegCompResult CompareSegmentations(const std::vector<std::uint32_t>& machine,
                                   const std::vector<std::uint32_t>& truth, const PointCloud* points,
                                   const SegCompConfig& config) {
  Validate(config);
  if (machine.size() != truth.size())
    throw std::invalid_argument("CompareSegmentations: " + std::to_string(machine.size()) + " machine labels for " +
                                std::to_string(truth.size()) + " ground-truth labels");
  if (points != nullptr && points->size() != truth.size())
    throw std::invalid_argument("CompareSegmentations: cloud has " + std::to_string(points->size()) +
                                " points for " + std::to_string(truth.size()) + " labels");
  const Tables tables = BuildTables(machine, truth);
  SegCompResult r = Classify(tables, config.tolerance);
  if (config.compute_angles && points != nullptr) AngleMetric(machine, truth, *points, config, r);
  return r;
}

std::vector<SegCompResult> SweepTolerance(const std::vector<std::uint32_t>& machine,
                                          const std::vector<std::uint32_t>& truth,
                                          const std::vector<double>& tolerances) {
  if (machine.size() != truth.size())
    throw std::invalid_argument("SweepTolerance: label vectors differ in size");
  const Tables tables = BuildTables(machine, truth);
  std::vector<SegCompResult> out;
  for (double t : tolerances) {
    SegCompConfig c;
    c.tolerance = t;
    Validate(c);
    out.push_back(Classify(tables, t));
  }
  return out;
}

}  // namespace facet::evaluation
