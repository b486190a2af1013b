#include "detail/finalize.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "detail/region_grower.hpp"

namespace facet::detail {

std::optional<SegmentationStatus> PrepareLabels(const PointCloud& cloud, std::size_t theta,
                                                std::vector<std::uint32_t>& labels, std::size_t& valid) {
  valid = 0;
  if (cloud.empty()) return SegmentationStatus::kEmptyCloud;
  if (cloud.size() >= kCellFlag)
    throw std::invalid_argument("segmentation: clouds of 2^31 points or more are not supported");
  labels.assign(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const bool finite = IsFinitePoint(cloud.points[i]);
    valid += finite;
    labels[i] = finite ? 0u : kInvalidLabel;
  }
  if (valid == 0) return SegmentationStatus::kNoValidPoints;
  if (valid <= theta) return SegmentationStatus::kTooFewPoints;
  return std::nullopt;
}

SegmentationResult EmptyResult(const PointCloud& cloud, SegmentationStatus status) {
  SegmentationResult r;
  r.status = status;
  r.labels.assign(cloud.size(), 0);
  r.unexplained_count = cloud.CountValid();
  return r;
}

namespace {
// No plane at all: tell a degenerate point set (identical or collinear) from one without a large plane.
SegmentationStatus NoPlaneStatus(const PointCloud& cloud) {
  PlaneAccumulator all;
  bool first = true;
  for (const auto& p : cloud.points) {
    if (!p.allFinite()) continue;
    if (first) all = PlaneAccumulator(p.cast<double>());
    first = false;
    all.Add(p.cast<double>());
  }
  return all.Fit().valid ? SegmentationStatus::kNoPlaneFound : SegmentationStatus::kDegenerate;
}
}  // namespace

SegmentationResult Finalize(const PointCloud& cloud, std::vector<std::uint32_t>&& labels,
                            const std::vector<PlaneAccumulator>& regions, std::vector<SharedPoint>&& shared,
                            std::size_t theta) {
  SegmentationResult r;
  FinalizeScratch scratch;
  Finalize(cloud, std::move(labels), regions, std::move(shared), theta, scratch, r);
  return r;
}

void Finalize(const PointCloud& cloud, std::vector<std::uint32_t>&& labels, const std::vector<PlaneAccumulator>& regions,
              std::vector<SharedPoint>&& shared, std::size_t theta, FinalizeScratch& scratch, SegmentationResult& r,
              const std::vector<std::uint32_t>* label_regions) {
  const Eigen::Vector3d viewpoint = SensorOrigin(cloud);
  auto& order = scratch.order;
  order.clear();
  for (std::uint32_t k = 0; k < regions.size(); ++k)
    if (regions[k].count() > theta) order.push_back(k);
  // Largest first, ties in id order (std::sort with the tie-break: std::stable_sort would allocate).
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return regions[a].count() != regions[b].count() ? regions[a].count() > regions[b].count() : a < b;
  });
  auto& new_id = scratch.new_id;
  new_id.assign(regions.size() + 1, 0);
  r.planes.clear();
  for (std::uint32_t rank = 0; rank < order.size(); ++rank) {
    new_id[order[rank] + 1] = rank + 1;
    r.planes.push_back(DescribePlane(regions[order[rank]], viewpoint));
  }
  if (label_regions != nullptr) {  // label l -> region (*label_regions)[l − 1] -> its new id
    auto& composed = scratch.composed;
    composed.assign(label_regions->size() + 1, 0);
    for (std::size_t l = 1; l < composed.size(); ++l) composed[l] = new_id[(*label_regions)[l - 1]];
    new_id.swap(composed);
  }
  // Branch-free: new_id[0] is 0, an invalid point reads it too and is not counted.
  std::size_t invalid = 0, zero = 0;
  auto relabel = [&](std::uint32_t& l) {
    const bool is_invalid = l == kInvalidLabel;
    l = new_id[is_invalid ? 0u : l];  // 0 for a dissolved region
    invalid += is_invalid;
    zero += l == 0;
  };
  std::size_t i = 0;
#if defined(__SSE2__)
  // Labels come in runs (a region's pixels along a row): eight equal labels take one look-up and
  // one pair of stores, the same values and counts as eight calls of relabel.
  for (; i + 8 <= labels.size(); i += 8) {
    auto* p = reinterpret_cast<__m128i*>(labels.data() + i);
    const __m128i a = _mm_loadu_si128(p), b = _mm_loadu_si128(p + 1);
    const __m128i first = _mm_shuffle_epi32(a, 0);
    if (_mm_movemask_epi8(_mm_and_si128(_mm_cmpeq_epi32(a, first), _mm_cmpeq_epi32(b, first))) != 0xFFFF) {
      for (std::size_t k = i; k < i + 8; ++k) relabel(labels[k]);
      continue;
    }
    const std::uint32_t l = labels[i];
    const bool is_invalid = l == kInvalidLabel;
    const std::uint32_t mapped = new_id[is_invalid ? 0u : l];
    const __m128i value = _mm_set1_epi32(static_cast<int>(mapped));
    _mm_storeu_si128(p, value);
    _mm_storeu_si128(p + 1, value);
    invalid += is_invalid ? 8 : 0;
    zero += mapped == 0 ? 8 : 0;
  }
#endif
  for (; i < labels.size(); ++i) relabel(labels[i]);
  const std::size_t unexplained = zero - invalid;
  for (auto& s : shared) s.plane_id = new_id[s.plane_id];
  std::erase_if(shared, [](const SharedPoint& s) { return s.plane_id == 0; });
  r.labels = std::move(labels);
  r.shared = std::move(shared);
  r.unexplained_count = unexplained;
  r.status = r.planes.empty() ? NoPlaneStatus(cloud) : SegmentationStatus::kOk;
}

}  // namespace facet::detail
