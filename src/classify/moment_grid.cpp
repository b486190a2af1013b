#include "detail/moment_grid.hpp"

#include <algorithm>
#include <cmath>

namespace facet::classify::detail {
namespace {

std::size_t HashKey(const CellKey& k) {
  std::uint64_t h = static_cast<std::uint32_t>(k.x);
  h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(k.y);
  h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(k.z);
  h *= 0x9E3779B97F4A7C15ull;
  return static_cast<std::size_t>(h >> 20);
}

std::int32_t FloorDiv2(std::int32_t v) { return v >= 0 ? v / 2 : -((-v + 1) / 2); }

}  // namespace

void Moments::Add(const Eigen::Vector3d& q, double w) {
  n += w;
  sum += w * q;
  sq += w * Eigen::Matrix<double, 6, 1>(q.x() * q.x(), q.x() * q.y(), q.x() * q.z(), q.y() * q.y(),
                                        q.y() * q.z(), q.z() * q.z());
}

void Moments::AddScaled(const Moments& m, double w) {
  n += w * m.n;
  sum += w * m.sum;
  sq += w * m.sq;
}

Eigen::Matrix3d Moments::Covariance() const {
  if (!(n > 0)) return Eigen::Matrix3d::Zero();
  const Eigen::Vector3d mean = sum / n;
  Eigen::Matrix3d c;
  c << sq(0), sq(1), sq(2), sq(1), sq(3), sq(4), sq(2), sq(4), sq(5);
  return c / n - mean * mean.transpose();
}

namespace {

/// Slots for up to `cells` cells at load ≤ 1/2.
std::size_t SlotCount(std::size_t cells) {
  std::size_t n = 1024;
  while (n < 2 * cells) n *= 2;
  return n;
}


/// Open-addressing slots (load <= 1/2) for `keys`.
std::vector<std::int32_t> MakeSlots(const std::vector<CellKey>& keys) {
  std::vector<std::int32_t> slots(SlotCount(keys.size()), -1);
  const std::size_t mask = slots.size() - 1;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    std::size_t s = HashKey(keys[i]) & mask;
    while (slots[s] >= 0) s = (s + 1) & mask;
    slots[s] = static_cast<std::int32_t>(i);
  }
  return slots;
}

/// Index of `key` in `keys` through `slots`; keys.size() when absent.
std::size_t Probe(const std::vector<std::int32_t>& slots, const std::vector<CellKey>& keys, const CellKey& key) {
  const std::size_t mask = slots.size() - 1;
  for (std::size_t s = HashKey(key) & mask;; s = (s + 1) & mask) {
    const std::int32_t i = slots[s];
    if (i < 0) return keys.size();
    if (keys[static_cast<std::size_t>(i)] == key) return static_cast<std::size_t>(i);
  }
}

}  // namespace

MomentGrid::MomentGrid(const std::vector<Eigen::Vector3d>& points, double cell_m)
    : cell_(cell_m), inverse_cell_(1.0 / cell_m) {
  // At most one cell per point; fine grids hold about that many, coarse ones far fewer.
  slots_.assign(SlotCount(std::min<std::size_t>(points.size(), 1u << 16)), -1);
  for (const Eigen::Vector3d& q : points) Insert(KeyOf(q)).Add(q);
  Finish();
}

MomentGrid MomentGrid::Coarsened() const {
  MomentGrid g(2.0 * cell_);
  g.slots_.assign(SlotCount(keys_.size() / 4), -1);
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    const CellKey& k = keys_[i];
    g.Insert({FloorDiv2(k.x), FloorDiv2(k.y), FloorDiv2(k.z)}).AddScaled(moments_[i], 1.0);
  }
  g.Finish();
  return g;
}

CellKey MomentGrid::KeyOf(const Eigen::Vector3d& q) const {
  return {static_cast<std::int32_t>(std::floor(q.x() * inverse_cell_)),
          static_cast<std::int32_t>(std::floor(q.y() * inverse_cell_)),
          static_cast<std::int32_t>(std::floor(q.z() * inverse_cell_))};
}

std::size_t MomentGrid::IndexOf(const CellKey& key) const { return Probe(slots_, keys_, key); }

const Moments* MomentGrid::Find(const CellKey& key) const {
  const std::size_t i = IndexOf(key);
  return i < keys_.size() ? &moments_[i] : nullptr;
}

Moments& MomentGrid::Insert(const CellKey& key) {
  if (2 * (keys_.size() + 1) > slots_.size()) Grow();
  const std::size_t mask = slots_.size() - 1;
  std::size_t s = HashKey(key) & mask;
  for (;; s = (s + 1) & mask) {
    const std::int32_t i = slots_[s];
    if (i < 0) break;
    if (keys_[static_cast<std::size_t>(i)] == key) return moments_[static_cast<std::size_t>(i)];
  }
  slots_[s] = static_cast<std::int32_t>(keys_.size());
  keys_.push_back(key);
  moments_.emplace_back();
  return moments_.back();
}


void MomentGrid::Finish() {
  // Bucket the cells by column (x, y) through a column hash, then sort each column by z.
  std::vector<std::uint32_t> column_of(keys_.size());
  {
    std::vector<std::int32_t> slots(SlotCount(keys_.size()), -1);
    const std::size_t mask = slots.size() - 1;
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      const CellKey col{keys_[i].x, keys_[i].y, 0};
      std::size_t s = HashKey(col) & mask;
      while (slots[s] >= 0 && !(column_keys_[static_cast<std::size_t>(slots[s])] == col)) s = (s + 1) & mask;
      if (slots[s] < 0) {
        slots[s] = static_cast<std::int32_t>(column_keys_.size());
        column_keys_.push_back(col);
        column_end_.push_back(0);
      }
      column_of[i] = static_cast<std::uint32_t>(slots[s]);
      ++column_end_[column_of[i]];  // the count for now
    }
    column_slots_ = std::move(slots);
  }
  column_begin_.resize(column_keys_.size());
  std::uint32_t next = 0;
  for (std::size_t c = 0; c < column_keys_.size(); ++c) {
    column_begin_[c] = next;
    next += column_end_[c];
    column_end_[c] = column_begin_[c];  // the fill position for now
  }
  std::vector<std::uint32_t> order(keys_.size());
  for (std::size_t i = 0; i < keys_.size(); ++i) order[column_end_[column_of[i]]++] = static_cast<std::uint32_t>(i);
  for (std::size_t c = 0; c < column_keys_.size(); ++c)
    std::sort(order.begin() + column_begin_[c], order.begin() + column_end_[c],
              [&](std::uint32_t a, std::uint32_t b) { return keys_[a].z < keys_[b].z; });
  std::vector<CellKey> keys(keys_.size());
  std::vector<Moments> moments(moments_.size());
  z_.resize(keys_.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    keys[i] = keys_[order[i]];
    moments[i] = moments_[order[i]];
    z_[i] = keys[i].z;
  }
  keys_ = std::move(keys);
  moments_ = std::move(moments);
  slots_ = MakeSlots(keys_);
}

void MomentGrid::Grow() {
  slots_.assign(2 * slots_.size(), -1);
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    std::size_t s = HashKey(keys_[i]) & mask;
    while (slots_[s] >= 0) s = (s + 1) & mask;
    slots_[s] = static_cast<std::int32_t>(i);
  }
}

Moments MomentGrid::BoxAround(const Eigen::Vector3d& q, int block) const {
  // The block of block³ cells whose centre is nearest to q: lo = round(q / cell − block / 2).
  const double shift = 0.5 - 0.5 * block;
  const std::int32_t lo[3] = {static_cast<std::int32_t>(std::floor(q.x() * inverse_cell_ + shift)),
                              static_cast<std::int32_t>(std::floor(q.y() * inverse_cell_ + shift)),
                              static_cast<std::int32_t>(std::floor(q.z() * inverse_cell_ + shift))};
  Moments m;
  for (int dx = 0; dx < block; ++dx)
    for (int dy = 0; dy < block; ++dy) {
      const std::size_t c = Probe(column_slots_, column_keys_, {lo[0] + dx, lo[1] + dy, 0});
      if (c == column_keys_.size()) continue;
      const auto end = z_.begin() + column_end_[c];
      for (auto z = std::lower_bound(z_.begin() + column_begin_[c], end, lo[2]); z != end && *z < lo[2] + block; ++z)
        m.AddScaled(moments_[static_cast<std::size_t>(z - z_.begin())], 1.0);
    }
  return m;
}

}  // namespace facet::classify::detail
