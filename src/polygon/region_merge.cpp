// MergeCoplanarRegions (merge.hpp), seed 001 §3.2 on label-grid contours.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "detail/label_contours.hpp"
#include "facet/core/plane_accumulator.hpp"
#include "facet/core/validate.hpp"
#include "facet/polygon/merge.hpp"

namespace facet::polygon {
namespace {

struct Shared {
  std::uint32_t runs = 0;     // sequences of common edges seen from the lower label's rings
  std::uint32_t length = 0;   // vertices on them
};

// Runs of vertices whose other side is label m, for every ring of label l.
std::map<std::pair<std::uint32_t, std::uint32_t>, Shared> SharedSequences(const std::vector<std::uint32_t>& labels,
                                                                          std::uint32_t w, std::uint32_t h) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, Shared> shared;
  for (const detail::ContourRing& traced : detail::TraceLabelContours(labels, w, h)) {
    detail::ContourRing ring{traced.label, {}, traced.signed_area_px};
    for (const detail::ContourVertex& v : traced.vertices)
      if (!v.corner()) ring.vertices.push_back(v);  // corners border nothing
    const std::size_t n = ring.vertices.size();
    auto other = [&](std::size_t k) {
      const Eigen::Vector2i g = detail::OtherPixel(ring.vertices[k % n], w);
      if (g.x() < 0 || g.y() < 0 || g.x() >= static_cast<int>(w) || g.y() >= static_cast<int>(h)) return 0u;
      return labels[static_cast<std::size_t>(g.y()) * w + static_cast<std::size_t>(g.x())];
    };
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t m = other(k);
      if (m == 0 || m == ring.label) continue;
      Shared& s = shared[{ring.label, m}];
      ++s.length;
      if (other(k + n - 1) != m) ++s.runs;
    }
    // A ring whose every vertex borders m has no run start: count it once.
    if (n > 0) {
      const std::uint32_t m = other(0);
      bool all = m != 0;
      for (std::size_t k = 1; k < n && all; ++k) all = other(k) == m;
      if (all) ++shared[{ring.label, m}].runs;
    }
  }
  return shared;
}

double PlaneAngleDeg(const Plane& a, const Plane& b) {
  const double c = std::clamp(std::abs(a.normal.dot(b.normal)), 0.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

}  // namespace

void Validate(const MergeConfig& c) {
  RequireConfig("MergeConfig", c.max_angle_deg > 0.0 && c.max_angle_deg < 90.0, "max_angle_deg",
                c.max_angle_deg, "in (0, 90)");
  RequireConfig("MergeConfig", c.max_offset_m > 0.0, "max_offset_m", c.max_offset_m, "> 0");
  RequireConfig("MergeConfig", c.max_merged_rms_m > 0.0, "max_merged_rms_m", c.max_merged_rms_m, "> 0");
  RequireConfig("MergeConfig", c.max_rounds >= 1, "max_rounds", c.max_rounds, ">= 1");
}

RegionMergeResult MergeCoplanarRegions(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                                       const std::vector<Plane>& planes, const MergeConfig& config) {
  Validate(config);
  if (labels.size() != cloud.size()) throw std::invalid_argument("MergeCoplanarRegions: labels.size() != cloud.size()");
  const std::size_t k_max = planes.size();
  std::vector<std::uint32_t> current(labels.size(), 0);
  std::vector<PlaneAccumulator> moments(k_max + 1);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] > k_max) throw std::invalid_argument("MergeCoplanarRegions: label " + std::to_string(labels[i]) + " exceeds the planes");
    if (labels[i] == 0 || !cloud.IsValid(i)) continue;
    current[i] = labels[i];
    moments[labels[i]].Add(cloud.points[i].cast<double>());
  }
  std::vector<Plane> plane_of(planes.begin(), planes.end());
  plane_of.insert(plane_of.begin(), Plane{});
  std::vector<std::uint32_t> parent(k_max + 1);
  for (std::size_t k = 0; k <= k_max; ++k) parent[k] = static_cast<std::uint32_t>(k);
  RegionMergeResult result;
  while (cloud.organized() && result.rounds < config.max_rounds) {
    ++result.rounds;
    const auto shared = SharedSequences(current, cloud.width, cloud.height);
    struct Candidate {
      std::uint32_t a, b, length;
    };
    std::vector<Candidate> candidates;
    for (const auto& [key, s] : shared) {
      const auto [a, b] = key;
      if (a > b || s.runs != 1) continue;
      const auto back = shared.find({b, a});
      if (back == shared.end() || back->second.runs != 1) continue;
      const Plane& pa = plane_of[a];
      const Plane& pb = plane_of[b];
      if (PlaneAngleDeg(pa, pb) > config.max_angle_deg) continue;
      if (std::abs(pb.SignedDistance(moments[a].Centroid())) > config.max_offset_m ||
          std::abs(pa.SignedDistance(moments[b].Centroid())) > config.max_offset_m)
        continue;
      PlaneAccumulator both = moments[a];
      both += moments[b];
      const PlaneFit fit = both.Fit();
      if (!fit.valid || std::sqrt(fit.mse) > config.max_merged_rms_m) continue;
      candidates.push_back({a, b, s.length});
    }
    if (candidates.empty()) break;
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& l, const Candidate& r) {
      return l.length != r.length ? l.length > r.length : std::make_pair(l.a, l.b) < std::make_pair(r.a, r.b);
    });
    std::vector<char> touched(k_max + 1, 0);
    std::vector<std::uint32_t> remap(k_max + 1);
    for (std::size_t k = 0; k <= k_max; ++k) remap[k] = static_cast<std::uint32_t>(k);
    for (const Candidate& c : candidates) {
      if (touched[c.a] || touched[c.b]) continue;
      touched[c.a] = touched[c.b] = 1;
      moments[c.a] += moments[c.b];
      moments[c.b].Clear();
      Plane refit = moments[c.a].Fit().plane;
      if (refit.normal.dot(plane_of[c.a].normal) < 0.0) refit = Plane{-refit.normal, -refit.d};
      plane_of[c.a] = refit;
      parent[c.b] = c.a;
      remap[c.b] = c.a;
      ++result.merges;
    }
    for (std::uint32_t& l : current) l = remap[l];
  }
  // Compact the surviving labels to 1..n in their original order.
  std::vector<std::uint32_t> final_label(k_max + 1, 0);
  for (std::size_t k = 1; k <= k_max; ++k) {
    if (parent[k] != k) continue;
    result.planes.push_back(plane_of[k]);
    final_label[k] = static_cast<std::uint32_t>(result.planes.size());
  }
  result.new_label_of.resize(k_max);
  for (std::size_t k = 1; k <= k_max; ++k) {
    std::uint32_t root = static_cast<std::uint32_t>(k);
    while (parent[root] != root) root = parent[root];
    result.new_label_of[k - 1] = final_label[root];
  }
  result.labels.resize(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) result.labels[i] = labels[i] == 0 ? 0 : result.new_label_of[labels[i] - 1];
  return result;
}

}  // namespace facet::polygon
