// Shared candidates for a batch of nearby queries (detail/query_batch.hpp).
#include "detail/query_batch.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace facet::classify::detail {

QueryBatch::QueryBatch(const PointCloud& cloud, const NeighborSearch& index, std::size_t candidates)
    : cloud_(cloud), search_(index), candidates_(candidates) {
  if (candidates == 0) throw std::invalid_argument("QueryBatch: candidates must be >= 1");
}

void QueryBatch::Start(const std::uint32_t* queries, std::size_t count) {
  queries_ = queries;
  count_ = count;
  ready_ = false;
}

void QueryBatch::Gather() {
  ready_ = true;
  reach_m_ = -1.0;
  x_.clear(), y_.clear(), z_.clear(), index_.clear();
  size_ = 0;
  if (count_ == 0) return;
  Eigen::Vector3f lo = cloud_.points[queries_[0]], hi = lo;
  for (std::size_t t = 1; t < count_; ++t) {
    lo = lo.cwiseMin(cloud_.points[queries_[t]]);
    hi = hi.cwiseMax(cloud_.points[queries_[t]]);
  }
  centre_ = 0.5f * (lo + hi);
  ++gathered_;
  float squared = 0.0f;
  if (radius_m_ > 0.0) {
    squared = static_cast<float>(radius_m_ * radius_m_);
    search_.Within(centre_, squared, scratch_);
  } else {
    // The first batch: the K nearest of the centre (every point nearer than the K-th; all points
    // where the index holds no more).
    search_.Nearest(centre_, candidates_, std::numeric_limits<float>::infinity(), scratch_);
    if (scratch_.empty()) return;
    squared = scratch_.size() < candidates_ ? std::numeric_limits<float>::infinity()
                                            : std::nextafter(KeySquared(scratch_.back()), 0.0f);
    if (scratch_.size() == candidates_)  // keep those strictly nearer than the K-th (its ties may be missing)
      while (!scratch_.empty() && KeySquared(scratch_.back()) > squared) scratch_.pop_back();
  }
  const std::size_t n = scratch_.size();
  size_ = n;
  if (squared == std::numeric_limits<float>::infinity()) {
    reach_m_ = std::numeric_limits<double>::infinity();
  } else {
    // Every point with a float squared distance <= `squared` to the centre is here, so every true
    // distance <= √squared (1 − 1e-6) (its float square rounds by < 5 · 2⁻²⁴ relative).
    reach_m_ = std::sqrt(static_cast<double>(squared)) * (1.0 - 1e-6);
    // The next batch's radius: scaled towards K candidates, as on a surface (count ∝ r²), by at
    // most √2 per batch (speed only).
    const double scale =
        std::sqrt(static_cast<double>(candidates_) / static_cast<double>(std::max<std::size_t>(n, 1)));
    radius_m_ = std::sqrt(static_cast<double>(squared)) * std::clamp(scale, 0.7071, 1.4142);
  }
  // Candidates in kBuckets shells of equal area by their squared distance to the centre (a
  // counting sort), so the candidates a search can reach are a prefix (Reach).
  bucket_scale_ = std::isfinite(squared) && squared > 0.0f ? static_cast<float>(kBuckets) / squared : 0.0f;
  std::array<std::uint32_t, kBuckets + 1> start{};
  for (const NeighborKey key : scratch_) ++start[Bucket(KeySquared(key)) + 1];
  for (std::size_t b = 1; b <= kBuckets; ++b) start[b] += start[b - 1];
  bucket_end_ = start;
  // Padded to a multiple of 4 with NaN coordinates (Within's four-wide loop); index 0 never read.
  const std::size_t padded = (n + 3) / 4 * 4;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  x_.assign(padded, kNaN), y_.assign(padded, kNaN), z_.assign(padded, kNaN), index_.assign(padded, 0);
  for (const NeighborKey key : scratch_) {
    const std::size_t i = start[Bucket(KeySquared(key))]++;
    const std::uint32_t c = KeyIndex(key);
    const Eigen::Vector3f& p = cloud_.points[c];
    x_[i] = p.x(), y_[i] = p.y(), z_[i] = p.z(), index_[i] = c;
  }
  for (std::size_t b = 0; b < kBuckets; ++b) bucket_end_[b] = bucket_end_[b + 1];
}

float QueryBatch::SafeSquared(const Eigen::Vector3f& query) {
  if (!ready_) Gather();
  offset_m_ = query.allFinite() ? (query - centre_).cast<double>().norm() : 0.0;
  if (!(reach_m_ > 0.0) || !query.allFinite()) return -1.0f;
  if (reach_m_ == std::numeric_limits<double>::infinity()) return std::numeric_limits<float>::infinity();
  // Triangle inequality: |p − q| <= ρ = G − |q − c| gives |p − c| <= G, so p is a candidate. A
  // float squared distance <= ρ² (1 − 1e-5) is a true distance below ρ.
  const double rho = reach_m_ - offset_m_ * (1.0 + 1e-6);
  if (!(rho > 0.0)) return -1.0f;
  return static_cast<float>(rho * rho * (1.0 - 1e-5));
}

std::size_t QueryBatch::Reach(double radius_m, double offset_m) const {
  const double r = radius_m + offset_m;
  if (!(r < std::numeric_limits<double>::infinity()) || bucket_scale_ == 0.0f) return x_.size();
  // A float squared distance <= radius² to the query is a true distance below radius (1 + 3 · 2⁻²⁴),
  // so the true distance to the centre is below that + offset, and its float square below the
  // bound with the 1e-5 margin; the shells up to that bound's hold it (Bucket is monotone).
  const double bound = r * r * (1.0 + 1e-5);
  if (bound >= static_cast<double>(std::numeric_limits<float>::max())) return x_.size();
  return std::min<std::size_t>(x_.size(), (bucket_end_[Bucket(static_cast<float>(bound))] + 3) / 4 * 4);
}

std::size_t QueryBatch::Within(const Eigen::Vector3f& query, float max_squared, std::size_t end,
                               NeighborKey* out) const {
  const float qx = query.x(), qy = query.y(), qz = query.z();
  const float* x = x_.data();
  const float* y = y_.data();
  const float* z = z_.data();
  const std::uint32_t* id = index_.data();
  std::size_t n = 0, i = 0;
#if defined(__SSE2__)
  // Four candidates at a time (the padding is NaN: never within a bound); the same float operations
  // as the scalar form, so the same bits.
  const __m128 vx = _mm_set1_ps(qx), vy = _mm_set1_ps(qy), vz = _mm_set1_ps(qz),
               vb = _mm_set1_ps(max_squared);
  alignas(16) float d2[4];
  for (; i < end; i += 4) {
    const __m128 dx = _mm_sub_ps(vx, _mm_loadu_ps(x + i));
    const __m128 dy = _mm_sub_ps(vy, _mm_loadu_ps(y + i));
    const __m128 dz = _mm_sub_ps(vz, _mm_loadu_ps(z + i));
    const __m128 d = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    const int mask = _mm_movemask_ps(_mm_cmple_ps(d, vb));
    if (mask == 0) continue;
    _mm_store_ps(d2, d);
    for (int j = 0; j < 4; ++j) {
      out[n] = (static_cast<NeighborKey>(std::bit_cast<std::uint32_t>(d2[j])) << 32) |
               id[i + static_cast<std::size_t>(j)];
      n += static_cast<std::size_t>((mask >> j) & 1);
    }
  }
#else
  for (; i < end; ++i) {
    // nanoflann's L2_Simple_Adaptor: ((dx² + dy²) + dz²), d = query − point, in float.
    const float dx = qx - x[i], dy = qy - y[i], dz = qz - z[i];
    const float d2 = dx * dx + dy * dy + dz * dz;
    out[n] = (static_cast<NeighborKey>(std::bit_cast<std::uint32_t>(d2)) << 32) | id[i];
    n += d2 <= max_squared ? 1 : 0;
  }
#endif
  return n;
}

}  // namespace facet::classify::detail
