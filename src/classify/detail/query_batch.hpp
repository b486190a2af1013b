#pragma once
// Shared candidates for a batch of nearby queries ("leaf batching"; docs/classification.md, round 10).
//
// Consecutive queries in the tree's leaf order lie close together, so their neighbourhoods overlap.
// A batch (the queries of one tree leaf) gathers, once, every point within G of its centre c (one
// exact tree search; G is the K-th nearest distance for the first batch, then scaled per batch
// towards K candidates): every indexed point p with |p − c| <= G is among them. By the triangle
// inequality a query q of the batch then finds, among the candidates, every point within
// ρ(q) = G − |q − c| of itself: any search of q whose answer lies within ρ(q) is answered exactly
// from the candidates (the same keys as the tree's, so the same list and the same ties), and any
// other goes to the tree as before. Float margins: the tree's squared distances are float
// ((dx² + dy²) + dz², relative error < 5 · 2⁻²⁴); G is shrunk by 1e-6 and ρ² by 1e-5 relative.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "neighbor_search.hpp"

namespace facet::classify::detail {

/// [points] a batch's candidates: the first batch gathers the K nearest of its centre, later ones
/// all points within a radius scaled towards K. Speed only: measured on Oakland, one tree leaf (<= 32
/// queries) per batch, docs/classification.md round 10 (64–768 measured; 128 the fewest instructions).
inline constexpr std::size_t kBatchCandidates = 128;

class QueryBatch {
 public:
  /// A batch over `index` that gathers `candidates` (>= 1) points per batch.
  QueryBatch(const PointCloud& cloud, const NeighborSearch& index, std::size_t candidates);

  /// Starts a new batch of query points (cloud indices of valid points; not owned, must outlive the
  /// batch's use). Its centre is the middle of their bounding box. The candidates are gathered on
  /// the first SafeSquared call (a batch whose queries never need them costs no search).
  void Start(const std::uint32_t* queries, std::size_t count);

  /// [m²] every indexed point p whose float squared distance to `query` is <= this is among the
  /// candidates; −1 where the candidates guarantee nothing for this query (it lies too far from
  /// the centre); +∞ where the candidates are every indexed point.
  float SafeSquared(const Eigen::Vector3f& query);

  /// [m] |query − centre| of the last SafeSquared call (what the triangle inequality adds).
  double offset_m() const { return offset_m_; }

  /// Candidates that can lie within `radius_m` [m] of a query `offset_m` [m] from the centre: they
  /// are grouped in 16 equal-area shells of their distance to the centre, so these are a prefix
  /// (whole shells, rounded up to a multiple of 4), the first Reach(...) of them: every candidate
  /// p with a float squared distance <= radius_m² to the query is in it.
  std::size_t Reach(double radius_m, double offset_m) const;

  /// Writes to out[0, n) (room for `end` keys) the key of every candidate among the first `end` whose
  /// float squared distance to `query` is <= max_squared [m²] (NeighborSearch's keys: float bits of
  /// ((dx² + dy²) + dz²), d = query − p, then the cloud index), in the candidates' order; returns
  /// n, how many. `end` is a Reach result. Valid after SafeSquared.
  std::size_t Within(const Eigen::Vector3f& query, float max_squared, std::size_t end,
                     NeighborKey* out) const;

  std::size_t size() const { return size_; }  ///< candidates of the current batch, once gathered

  /// Batches started and gathered so far (for tests and measurements).
  std::size_t gathered() const { return gathered_; }

 private:
  void Gather();
  static constexpr std::size_t kBuckets = 16;
  /// The shell of a squared distance to the centre: monotone in it, kBuckets − 1 at most.
  std::size_t Bucket(float squared) const {
    const float b = squared * bucket_scale_;
    return b < static_cast<float>(kBuckets - 1) ? static_cast<std::size_t>(b) : kBuckets - 1;
  }
  const PointCloud& cloud_;
  const NeighborSearch& search_;
  std::size_t candidates_;
  const std::uint32_t* queries_ = nullptr;
  std::size_t count_ = 0;
  bool ready_ = false;
  Eigen::Vector3f centre_ = Eigen::Vector3f::Zero();
  double reach_m_ = -1.0;  ///< G shrunk by its margin [m]; +∞: the candidates are every point
  double offset_m_ = 0.0;
  double radius_m_ = 0.0;      ///< [m] the next gather's radius about its centre (0: the K nearest)
  float bucket_scale_ = 0.0f;  ///< [1/m²] kBuckets / the gather's squared radius (0: no shells)
  std::array<std::uint32_t, kBuckets + 1> bucket_end_{};  ///< candidates in shells [0, b] end at [b]
  std::vector<float> x_, y_, z_;      ///< candidates' coordinates, padded with NaN to a multiple of 4
  std::vector<std::uint32_t> index_;  ///< cloud index per candidate
  std::size_t size_ = 0;
  std::vector<NeighborKey> scratch_;
  std::size_t gathered_ = 0;
};

}  // namespace facet::classify::detail
