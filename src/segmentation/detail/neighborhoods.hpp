#pragma once
// Candidate neighbourhoods (the range image's 8-neighbourhood, a kd-tree table for unorganized
// clouds) and the random visiting order of seed points.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/search/huge_pages.hpp"
#include "facet/search/radix_sort.hpp"

namespace facet::detail {

/// Calls f(i) once for every i in [0, n), in a pseudo-random order drawn from `rng`: a random start
/// and a random stride coprime to n (a full cycle, O(1) memory, no shuffle of n indices).
template <class F>
void ForEachInRandomOrder(std::size_t n, std::mt19937_64& rng, F&& f) {
  if (n == 0) return;
  std::uint64_t stride = 1;
  if (n > 2) {
    std::uniform_int_distribution<std::uint64_t> pick(n / 3, (2 * n) / 3);
    stride = pick(rng);
    while (std::gcd(stride, static_cast<std::uint64_t>(n)) != 1) ++stride;
  }
  std::uint64_t i = std::uniform_int_distribution<std::uint64_t>(0, n - 1)(rng);
  for (std::size_t t = 0; t < n; ++t) {
    f(static_cast<std::uint32_t>(i));
    i += stride;
    if (i >= n) i -= n;
  }
}

inline constexpr std::uint32_t kNoNeighbor = 0xFFFFFFFFu;

/// Asks the cache for the line holding `p` (no effect on results). Inline asm on x86: GCC 12
/// deletes a __builtin_prefetch inside a small helper (it infers the helper has no side effects
/// and drops the call before inlining).
inline void PrefetchLine(const void* p) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
#else
  __builtin_prefetch(p);
#endif
}

/// λ1 of the moments' covariance (the plane MSE), eigenvalues only.
double LowestEigenvalue(const PlaneAccumulator& moments);

/// A point's local moments for the flattest-first score: the count, Σq and the six distinct
/// entries of Σqqᵀ, q = p − origin (double). Add() performs PlaneAccumulator::Add's operations on
/// those entries in the same order (the mirrored three are the same products, q_a·q_b = q_b·q_a;
/// SSE2 has no fused multiply-add, so each product and sum rounds as the scalar code's), so
/// LowestEigenvalue below returns the same bits as on the PlaneAccumulator. With SSE2 the sums
/// are kept in pairs: GCC 12's own vectorisation of the scalar form spilled them (~60
/// instructions per neighbour, ~20 here).
class LocalMoments {
 public:
  explicit LocalMoments(const Eigen::Vector3f& origin) {
#if defined(__SSE2__)
    o_xy_ = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(origin.data()))));
    o_z_ = static_cast<double>(origin.z());
#else
    o_ = origin.cast<double>();
#endif
  }
  /// Adds p − origin.
  void Add(const Eigen::Vector3f& p) {
    ++count_;
#if defined(__SSE2__)
    const __m128d q_xy = _mm_sub_pd(
        _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p.data())))), o_xy_);
    const __m128d q_z = _mm_set_sd(static_cast<double>(p.z()) - o_z_);
    const __m128d q_yz = _mm_unpacklo_pd(_mm_unpackhi_pd(q_xy, q_xy), q_z);  // (qy, qz)
    const __m128d q_xz = _mm_unpacklo_pd(q_xy, q_z);                         // (qx, qz)
    s_xy_ = _mm_add_pd(s_xy_, q_xy);
    s_z_ = _mm_add_sd(s_z_, q_z);
    s_xx_yy_ = _mm_add_pd(s_xx_yy_, _mm_mul_pd(q_xy, q_xy));
    s_xy_yz_ = _mm_add_pd(s_xy_yz_, _mm_mul_pd(q_xy, q_yz));
    s_xz_zz_ = _mm_add_pd(s_xz_zz_, _mm_mul_pd(q_xz, _mm_unpacklo_pd(q_z, q_z)));
#else
    const Eigen::Vector3d q = p.cast<double>() - o_;
    s_ += q;
    s_xx_yy_zz_ += q.cwiseProduct(q);
    s_xy_yz_xz_ += Eigen::Vector3d(q.x() * q.y(), q.y() * q.z(), q.x() * q.z());
#endif
  }
  std::uint64_t count() const { return count_; }
  /// Σq (x, y, z), then Σqqᵀ as xx, yy, zz, xy, yz, xz.
  void Sums(double s[3], double ss[6]) const {
#if defined(__SSE2__)
    double pair[2];
    _mm_storeu_pd(pair, s_xy_), s[0] = pair[0], s[1] = pair[1];
    s[2] = _mm_cvtsd_f64(s_z_);
    _mm_storeu_pd(pair, s_xx_yy_), ss[0] = pair[0], ss[1] = pair[1];
    _mm_storeu_pd(pair, s_xy_yz_), ss[3] = pair[0], ss[4] = pair[1];
    _mm_storeu_pd(pair, s_xz_zz_), ss[5] = pair[0], ss[2] = pair[1];
#else
    for (int a = 0; a < 3; ++a) s[a] = s_[a], ss[a] = s_xx_yy_zz_[a], ss[3 + a] = s_xy_yz_xz_[a];
#endif
  }

 private:
  std::uint64_t count_ = 0;
#if defined(__SSE2__)
  __m128d o_xy_, s_xy_ = _mm_setzero_pd(), s_z_ = _mm_setzero_pd(), s_xx_yy_ = _mm_setzero_pd(),
                 s_xy_yz_ = _mm_setzero_pd(), s_xz_zz_ = _mm_setzero_pd();
  double o_z_;
#else
  Eigen::Vector3d o_, s_ = Eigen::Vector3d::Zero(), s_xx_yy_zz_ = Eigen::Vector3d::Zero(),
                      s_xy_yz_xz_ = Eigen::Vector3d::Zero();
#endif
};
/// λ1 of the covariance of `m`, formed as PlaneAccumulator::Covariance forms it.
double LowestEigenvalue(const LocalMoments& m);
/// A lower bound of LowestEigenvalue(m) (det / the sum of the principal 2×2 minors, less a
/// rounding slack), >= 0, without the eigen solve: tight for flat neighbourhoods.
double LowestEigenvalueLowerBound(const LocalMoments& m);

/// For each valid point the k nearest other points within `radius` (row of k entries, padded
/// with kNoNeighbor, ties by index). Invalid points get empty rows. A finite radius uses the sorted
/// voxel grid (facet/search/neighbor_table.hpp), an infinite one the kd-tree.
std::vector<std::uint32_t> NeighborTable(const PointCloud& cloud, std::size_t k, float radius);

/// The 8-neighbourhood of a W×H range image (seed 000 §IV), in constant time.
struct ImageNeighbors {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  template <class F>
  void operator()(std::uint32_t i, F&& f) const {
    const std::uint32_t u = i % width;
    const std::uint32_t v = i / width;
    const bool left = u > 0, right = u + 1 < width;
    if (v > 0) {
      if (left) f(i - width - 1);
      f(i - width);
      if (right) f(i - width + 1);
    }
    if (left) f(i - 1);
    if (right) f(i + 1);
    if (v + 1 < height) {
      if (left) f(i + width - 1);
      f(i + width);
      if (right) f(i + width + 1);
    }
  }
  /// The neighbours j > i only (each pair once): right, and the three below.
  template <class F>
  void ForEachForward(std::uint32_t i, F&& f) const {
    const std::uint32_t u = i % width;
    const bool right = u + 1 < width;
    if (right) f(i + 1);
    if (i / width + 1 < height) {
      if (u > 0) f(i + width - 1);
      f(i + width);
      if (right) f(i + width + 1);
    }
  }
  /// f(i, j) for every neighbouring pair once (j > i), row by row: a scan of the whole image
  /// without the division of ForEachForward.
  template <class F>
  void ForEachPair(F&& f) const {
    for (std::uint32_t v = 0; v < height; ++v) {
      const std::uint32_t row = v * width;
      const bool below = v + 1 < height;
      for (std::uint32_t u = 0; u < width; ++u) {
        const std::uint32_t i = row + u;
        if (u + 1 < width) f(i, i + 1);
        if (below) {
          if (u > 0) f(i, i + width - 1);
          f(i, i + width);
          if (u + 1 < width) f(i, i + width + 1);
        }
      }
    }
  }
};

/// interior[i] = 1 where pixel i of a W×H label image has all 8 neighbours and each carries its
/// label (such a pixel is on no region border), else 0. Branch-free rows, so the compiler
/// vectorizes it: the border passes skip interior pixels without looking at their neighbours.
inline void MarkInterior(const std::vector<std::uint32_t>& labels, std::uint32_t width, std::uint32_t height,
                         std::vector<std::uint8_t>& interior) {
  interior.assign(labels.size(), 0);
  if (width < 3 || height < 3) return;
  for (std::uint32_t v = 1; v + 1 < height; ++v) {
    const std::uint32_t* a = labels.data() + static_cast<std::size_t>(v - 1) * width;
    const std::uint32_t* b = a + width;
    const std::uint32_t* c = b + width;
    std::uint8_t* m = interior.data() + static_cast<std::size_t>(v) * width;
    for (std::uint32_t u = 1; u + 1 < width; ++u) {
      const std::uint32_t l = b[u];
      m[u] = static_cast<std::uint8_t>((a[u - 1] == l) & (a[u] == l) & (a[u + 1] == l) & (b[u - 1] == l) &
                                       (b[u + 1] == l) & (c[u - 1] == l) & (c[u] == l) & (c[u + 1] == l));
    }
  }
}

/// Rows of a NeighborTable.
struct TableNeighbors {
  const std::vector<std::uint32_t>* table = nullptr;
  std::size_t k = 0;
  /// Asks the cache for row i ahead of its use (no effect on results).
  void Prefetch(std::uint32_t i) const { PrefetchLine(table->data() + static_cast<std::size_t>(i) * k); }
  template <class F>
  void operator()(std::uint32_t i, F&& f) const {
    const std::uint32_t* row = table->data() + static_cast<std::size_t>(i) * k;
    for (std::size_t t = 0; t < k && row[t] != kNoNeighbor; ++t) f(row[t]);
  }
  /// The neighbours j > i only.
  template <class F>
  void ForEachForward(std::uint32_t i, F&& f) const {
    (*this)(i, [&](std::uint32_t j) {
      if (j > i) f(j);
    });
  }
  /// f(i, j) for every neighbouring pair with j > i.
  template <class F>
  void ForEachPair(F&& f) const {
    const std::size_t n = k == 0 ? 0 : table->size() / k;
    for (std::uint32_t i = 0; i < n; ++i) ForEachForward(i, [&](std::uint32_t j) { f(i, j); });
  }
};

namespace flattest_detail {
/// A point's moments for its flattest-first score: itself (q = 0, as PlaneAccumulator(p_i).Add(p_i)
/// did) and its neighbours, origin at p_i.
template <class ForEachNeighbor>
LocalMoments Moments(const PointCloud& cloud, const ForEachNeighbor& for_each_neighbor, std::uint32_t i) {
  const Eigen::Vector3f& pi = cloud.points[i];
  LocalMoments local(pi);
  local.Add(pi);
  for_each_neighbor(i, [&](std::uint32_t j) { local.Add(cloud.points[j]); });
  return local;
}
inline bool Valid(const Eigen::Vector3f& p) { return p.x() * 0.0f + p.y() * 0.0f + p.z() * 0.0f == 0.0f; }
inline std::uint32_t FloatBits(double score) {
  return std::bit_cast<std::uint32_t>(static_cast<float>(score));
}
}  // namespace flattest_detail

/// Valid points ordered by the plane MSE of themselves and their neighbours, lowest first
/// (points with fewer than 2 neighbours are left out).
template <class ForEachNeighbor>
std::vector<std::uint32_t> FlattestFirst(const PointCloud& cloud, const ForEachNeighbor& for_each_neighbor) {
  std::vector<std::uint64_t> scores;  // the float bits of λ1 >= 0: ordered as the floats are
  std::vector<std::uint32_t> order;
  scores.reserve(cloud.size());
  order.reserve(cloud.size());
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    if (!flattest_detail::Valid(cloud.points[i])) continue;  // cloud.IsValid(i), inline
    const LocalMoments local = flattest_detail::Moments(cloud, for_each_neighbor, i);
    if (local.count() < 3) continue;
    scores.push_back(flattest_detail::FloatBits(LowestEigenvalue(local)));
    order.push_back(i);
  }
  search::StableSortByKey(scores, order);  // equal scores keep index order, as sorting the pairs did
  return order;
}

/// Calls visit(i) for the points of FlattestFirst's list in its order, skipping those with
/// !is_free(i) when they come up; a point that is not free must stay so (a grown or tried seed).
/// The same calls as `for (i : FlattestFirst(...)) if (is_free(i)) visit(i)`, but λ1 is solved
/// only for points still free when their lower bound (LowestEigenvalueLowerBound) comes up:
/// the list is sorted on the bounds, and a point's exact (λ1, index) key waits in a small heap
/// until no later bound can precede it. Once the first regions have grown most points are taken
/// before their turn, and their eigen solves are skipped. `prefetch(i)` (a hint, no effect on
/// the calls) is called kFreeAhead entries before point i's turn: the list is in score order, so
/// the state that is_free reads for it is scattered over the cloud and would miss the cache.
template <class ForEachNeighbor, class IsFree, class Visit, class Prefetch>
void ForEachFlattestFirst(const PointCloud& cloud, const ForEachNeighbor& for_each_neighbor, IsFree&& is_free,
                          Visit&& visit, Prefetch&& prefetch) {
  constexpr std::size_t kFreeAhead = 16;
  std::vector<std::uint64_t> bounds;  // the float bits of λ1's lower bound
  std::vector<std::uint32_t> order;
  search::ReserveOnHugePages(bounds, cloud.size());
  search::ReserveOnHugePages(order, cloud.size());
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    if (!flattest_detail::Valid(cloud.points[i])) continue;
    const LocalMoments local = flattest_detail::Moments(cloud, for_each_neighbor, i);
    if (local.count() < 3) continue;
    bounds.push_back(flattest_detail::FloatBits(LowestEigenvalueLowerBound(local)));
    order.push_back(i);
  }
  search::StableSortByKey(bounds, order);
  // (λ1 bits << 32 | index): ordered as FlattestFirst orders (score, then index); min-heap.
  std::vector<std::uint64_t> ready;
  const auto later = [](std::uint64_t a, std::uint64_t b) { return a > b; };
  const auto emit_below = [&](std::uint64_t limit) {
    while (!ready.empty() && ready.front() < limit) {
      std::pop_heap(ready.begin(), ready.end(), later);
      const auto i = static_cast<std::uint32_t>(ready.back());
      ready.pop_back();
      if (is_free(i)) visit(i);
    }
  };
  for (std::size_t t = 0; t < order.size(); ++t) {
    if (t + kFreeAhead < order.size()) prefetch(order[t + kFreeAhead]);
    const std::uint32_t i = order[t];
    // Every point after t has (score, index) >= (its bound, index) >= (bound_t, i).
    emit_below(bounds[t] << 32 | i);
    if (!is_free(i)) continue;
    const double score = LowestEigenvalue(flattest_detail::Moments(cloud, for_each_neighbor, i));
    ready.push_back(static_cast<std::uint64_t>(flattest_detail::FloatBits(score)) << 32 | i);
    std::push_heap(ready.begin(), ready.end(), later);
  }
  emit_below(~std::uint64_t{0});
}
/// The same without prefetch hints.
template <class ForEachNeighbor, class IsFree, class Visit>
void ForEachFlattestFirst(const PointCloud& cloud, const ForEachNeighbor& for_each_neighbor, IsFree&& is_free,
                          Visit&& visit) {
  ForEachFlattestFirst(cloud, for_each_neighbor, std::forward<IsFree>(is_free), std::forward<Visit>(visit),
                       [](std::uint32_t) {});
}

}  // namespace facet::detail
