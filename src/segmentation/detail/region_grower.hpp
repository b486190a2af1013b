#pragma once
// The inner loop of seed 000 algorithm 1, shared by the organized, unorganized and grow-largest
// segmentations: grow one region from a seed, nearest candidate first, with O(1) updates. On
// organized clouds the flat cells of a CellGrid join in one step (see cell_grid.hpp).
#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "cell_grid.hpp"
#include "facet/core/plane_accumulator.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "neighborhoods.hpp"

namespace facet::detail {

/// Queue entries with this bit name a cell instead of a point (clouds stay below 2^31 points).
inline constexpr std::uint32_t kCellFlag = 0x80000000u;
/// labels[] value of a NaN point during growing (written back as 0).
inline constexpr std::uint32_t kInvalidLabel = 0xFFFFFFFFu;

/// Thresholds resolved for one run.
struct GrowRule {
  float delta_sq = 0.0f;  ///< δ² [m²]
  double epsilon = 0.0;   ///< ε [m²] (fixed mode)
  double gamma = 0.0;     ///< γ [m] (fixed mode)
  bool noise_aware = false;
  RangeNoiseModel noise;
  double k_gamma = 0.0;
  double k_epsilon_sq = 0.0;
  double refit_fraction = 0.0;
  bool share = false;  ///< committed points may join again
  Eigen::Vector3d sensor = Eigen::Vector3d::Zero();

  static GrowRule From(const GrowThresholds& t, bool share, const Eigen::Vector3d& sensor_origin);
};

struct Candidate {
  float dist_sq;
  std::uint32_t index;  ///< point, or cell | kCellFlag
};
struct FartherFirst {
  bool operator()(const Candidate& a, const Candidate& b) const { return a.dist_sq > b.dist_sq; }
};

/// Neighbourhoods whose rows can be requested from memory ahead of use (TableNeighbors).
template <class T>
concept Prefetching = requires(const T& t, std::uint32_t i) { t.Prefetch(i); };

struct GrowerPointState {
  std::uint32_t queued = 0;  ///< == stamp: queued for (or member of) the current region
  std::uint32_t member = 0;  ///< == stamp: member of the current region
};
struct GrowerCellState {
  std::uint32_t tried = 0;   ///< == stamp: one-step join tried, or the cell has members
  std::uint32_t joined = 0;  ///< == stamp: joined in one step
};

/// A RegionGrower's buffers, handed from one grower to the next (RegionGrower::Release): the
/// stamps keep increasing, so the per-point state needs no clearing and nothing is allocated
/// once the buffers have the cloud's size.
struct GrowerBuffers {
  std::vector<GrowerPointState> state;
  std::vector<GrowerCellState> cell_state;
  std::vector<std::uint8_t> cell_blocked;
  std::vector<std::uint32_t> touched_cells;
  std::vector<Candidate> heap;
  std::vector<std::uint32_t> members;
  std::uint32_t stamp = 0;
};

class RegionGrower {
 public:
  /// `labels`: 0 = free, kInvalidLabel = NaN, else the id of a committed plane. `cells` may be
  /// disabled. Both must outlive the grower.
  RegionGrower(const std::vector<Eigen::Vector3f>& points, std::vector<std::uint32_t>& labels,
               const GrowRule& rule, const CellGrid& cells);
  /// The same, reusing the buffers a previous grower released.
  RegionGrower(const std::vector<Eigen::Vector3f>& points, std::vector<std::uint32_t>& labels,
               const GrowRule& rule, const CellGrid& cells, GrowerBuffers&& reuse);
  /// Gives the buffers back for the next grower (this grower is not used afterwards).
  GrowerBuffers Release();

  /// Grows one region from `seed`; `for_each_neighbor(i, f)` calls f(j) for each neighbour j of i.
  /// Afterwards members() lists the region (seed first), moments() holds its sums.
  template <class ForEachNeighbor>
  std::size_t Grow(std::uint32_t seed, ForEachNeighbor&& for_each_neighbor) {
    if (!BeginWithCell(seed, for_each_neighbor)) {
      Begin(seed);
      Propose(seed, for_each_neighbor);
    }
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), FartherFirst{});
      const std::uint32_t j = heap_.back().index;
      heap_.pop_back();
      if constexpr (Prefetching<std::remove_cvref_t<ForEachNeighbor>>) PrefetchNext(for_each_neighbor);
      if (j & kCellFlag) {
        PopCell(j & ~kCellFlag, for_each_neighbor);
        continue;
      }
      if (state_[j].member == stamp_) continue;  // joined with its cell meanwhile
      if (cells_.enabled() && TryCellOf(j, for_each_neighbor)) continue;
      if (!TryAdd(j)) continue;
      members_.push_back(j);
      state_[j].member = stamp_;
      Propose(j, for_each_neighbor);
    }
    return members_.size();
  }

  const std::vector<std::uint32_t>& members() const { return members_; }
  const PlaneAccumulator& moments() const { return moments_; }
  /// Call after the current region was committed: its cells take no part in later one-step joins.
  void BlockCurrentCells() {
    for (std::uint32_t c : touched_cells_) cell_blocked_[c] = 1;
  }
  /// Same for a region grown earlier (grow-largest commits the best of several trials).
  void BlockCellsOf(const std::vector<std::uint32_t>& members) {
    if (!cells_.enabled()) return;
    for (std::uint32_t m : members) cell_blocked_[cells_.CellOf(m)] = 1;
  }

 private:
  using PointState = GrowerPointState;
  using CellState = GrowerCellState;

  bool Eligible(std::uint32_t j) const {
    const std::uint32_t l = labels_[j];
    return l == 0 || (rule_.share && l != kInvalidLabel);
  }
  bool Free(std::uint32_t c) const { return cells_.Flat(c) && !cell_blocked_[c]; }

  void Push(float dist_sq, std::uint32_t index) {
    heap_.push_back({dist_sq, index});
    std::push_heap(heap_.begin(), heap_.end(), FartherFirst{});
  }

  // Unorganized clouds: the heap pops points all along the region's front, so each pop's row and
  // its neighbours' state miss the cache. The next pops are most likely the heap's top and its
  // two children: their rows and the top's neighbours (state, label, position) are requested now,
  // while this pop is processed. Prefetches only: the results do not change.
  template <class ForEachNeighbor>
  void PrefetchNext(const ForEachNeighbor& for_each_neighbor) const {
    const std::size_t n = std::min<std::size_t>(heap_.size(), 3);
    for (std::size_t t = 1; t < n; ++t)
      if (!(heap_[t].index & kCellFlag)) for_each_neighbor.Prefetch(heap_[t].index);
    if (n == 0 || (heap_[0].index & kCellFlag)) return;
    for_each_neighbor(heap_[0].index, [&](std::uint32_t q) {
      PrefetchLine(&state_[q]);
      PrefetchLine(&labels_[q]);
      PrefetchLine(&points_[q]);
    });
  }

  template <class ForEachNeighbor>
  void Propose(std::uint32_t i, ForEachNeighbor& for_each_neighbor) {
    const Eigen::Vector3f& p = points_[i];
    for_each_neighbor(i, [&](std::uint32_t j) {
      if (state_[j].queued == stamp_ || !Eligible(j)) return;
      const float d2 = (points_[j] - p).squaredNorm();
      if (!(d2 < rule_.delta_sq)) return;  // another region point may still propose j
      state_[j].queued = stamp_;
      if constexpr (Prefetching<std::remove_cvref_t<ForEachNeighbor>>) for_each_neighbor.Prefetch(j);
      Push(d2, j);
    });
  }

  // Queues point b keyed by its distance to the nearest member among its neighbours.
  template <class ForEachNeighbor>
  void PushFromMembers(std::uint32_t b, ForEachNeighbor& for_each_neighbor) {
    if (state_[b].queued == stamp_ || !Eligible(b)) return;
    float best = rule_.delta_sq;
    for_each_neighbor(b, [&](std::uint32_t q) {
      if (state_[q].member == stamp_) best = std::min(best, (points_[q] - points_[b]).squaredNorm());
    });
    if (!(best < rule_.delta_sq)) return;
    state_[b].queued = stamp_;
    Push(best, b);
  }

  // Point j (within δ of the region) lies in a cell: try to join the cell's inliers through j.
  template <class ForEachNeighbor>
  bool TryCellOf(std::uint32_t j, ForEachNeighbor& for_each_neighbor) {
    const std::uint32_t c = cells_.CellOf(j);
    if (cell_state_[c].tried == stamp_) return false;
    MarkTried(c);
    if (!Free(c) || !cells_.IsInlier(c, cells_.BitOf(j))) return false;
    const std::uint64_t mask = TryAddCell(c, j);
    if (mask == 0) return false;
    AddCellMembers(c, mask, for_each_neighbor);
    return state_[j].member == stamp_;
  }

  template <class ForEachNeighbor>
  bool BeginWithCell(std::uint32_t seed, ForEachNeighbor& for_each_neighbor) {
    if (!cells_.enabled()) return false;
    const std::uint32_t c = cells_.CellOf(seed);
    if (!Free(c) || !cells_.IsInlier(c, cells_.BitOf(seed))) return false;
    NextStamp();
    moments_ = PlaneAccumulator(cells_.Get(c).centroid);
    ResetRegion();
    MarkTried(c);
    AddCellMembers(c, TryAddCell(c, seed), for_each_neighbor);  // no plane yet: all inliers
    return true;
  }

  // Points of `mask` joined: the cell's other points and each side are offered to the region;
  // a free flat side cell becomes a cell candidate keyed by the nearest inlier pair across.
  template <class ForEachNeighbor>
  void AddCellMembers(std::uint32_t c, std::uint64_t mask, ForEachNeighbor& for_each_neighbor) {
    cell_state_[c].joined = stamp_;
    cells_.ForEachPixel(c, [&](std::uint32_t i, std::uint32_t bit) {
      if (!((mask >> bit) & 1u)) return;
      state_[i].queued = stamp_;
      state_[i].member = stamp_;
      members_.push_back(i);
    });
    if (static_cast<std::size_t>(std::popcount(mask)) < cells_.CellArea(c))
      cells_.ForEachPixel(c, [&](std::uint32_t i, std::uint32_t bit) {
        if (!((mask >> bit) & 1u)) PushFromMembers(i, for_each_neighbor);
      });
    for (int side = 0; side < 4; ++side) {
      const std::uint32_t c2 = cells_.Across(c, side);
      if (c2 == CellGrid::kNoCell || cell_state_[c2].joined == stamp_) continue;
      if (Free(c2) && cell_state_[c2].tried != stamp_) {
        float best = rule_.delta_sq;
        cells_.ForEachSidePair(c, side,
                               [&](std::uint32_t a, std::uint32_t b, std::uint32_t a_bit, bool b_in) {
                                 if (b_in && ((mask >> a_bit) & 1u))
                                   best = std::min(best, (points_[a] - points_[b]).squaredNorm());
                               });
        if (best < rule_.delta_sq) Push(best, c2 | kCellFlag);
        cells_.ForEachSidePair(c, side, [&](std::uint32_t, std::uint32_t b, std::uint32_t, bool b_in) {
          if (!b_in) PushFromMembers(b, for_each_neighbor);  // the side cell's outliers
        });
      } else {
        cells_.ForEachSidePair(c, side, [&](std::uint32_t a, std::uint32_t, std::uint32_t a_bit, bool) {
          if ((mask >> a_bit) & 1u) Propose(a, for_each_neighbor);
        });
      }
    }
  }

  // A cell candidate comes up: join it in one step, or enter it point by point from its border.
  template <class ForEachNeighbor>
  void PopCell(std::uint32_t c, ForEachNeighbor& for_each_neighbor) {
    if (cell_state_[c].joined == stamp_) return;
    if (cell_state_[c].tried != stamp_) {
      MarkTried(c);
      if (Free(c)) {
        const std::uint64_t mask = TryAddCell(c, CellGrid::kNoCell);
        if (mask != 0) {
          AddCellMembers(c, mask, for_each_neighbor);
          return;
        }
      }
    }
    cells_.ForEachBorderPixel(c, [&](std::uint32_t b) { PushFromMembers(b, for_each_neighbor); });
  }

  void MarkTried(std::uint32_t c) {
    if (cell_state_[c].tried == stamp_) return;
    cell_state_[c].tried = stamp_;
    touched_cells_.push_back(c);
  }

  void NextStamp();
  void ResetRegion();
  void Begin(std::uint32_t seed);
  bool TryAdd(std::uint32_t j);
  /// The inliers of flat cell c that may join (0: none). `entry` (a pixel of c, or kNoCell: some
  /// border pixel next to a member) connects them to the region. Updates the moments.
  std::uint64_t TryAddCell(std::uint32_t c, std::uint32_t entry);
  std::uint64_t TryAddCellPointwise(std::uint32_t c, std::uint32_t entry);
  void Merge(const PlaneAccumulator& moments, double sq_dist, double sigma_sq);
  void Refit();
  double SigmaSq(const Eigen::Vector3d& p) const {
    const double s = rule_.noise.Sigma((p - rule_.sensor).norm());
    return s * s;
  }

  const std::vector<Eigen::Vector3f>& points_;
  std::vector<std::uint32_t>& labels_;
  GrowRule rule_;
  const CellGrid& cells_;
  std::vector<PointState> state_;
  std::vector<CellState> cell_state_;
  std::vector<std::uint8_t> cell_blocked_;  ///< cell has points of a committed region
  std::vector<std::uint32_t> touched_cells_;
  std::uint32_t stamp_ = 0;
  std::vector<Candidate> heap_;
  std::vector<std::uint32_t> members_;
  PlaneAccumulator moments_;
  Plane plane_;
  bool have_plane_ = false;
  double sq_dist_sum_ = 0.0;   ///< Σ dist² of the members to plane_ (upper bound of N·MSE)
  double sigma_sq_sum_ = 0.0;  ///< Σ σ²(r) of the members (noise-aware ε)
  std::size_t next_refit_ = 3;
};

}  // namespace facet::detail
