#include "detail/moment_grid.hpp"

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

}  // namespace

MomentGrid::MomentGrid(const std::vector<Eigen::Vector3d>& points, double cell_m)
    : cell_(cell_m), inverse_cell_(1.0 / cell_m) {
  // At most one cell per point; fine grids hold about that many, coarse ones far fewer.
  slots_.assign(SlotCount(std::min<std::size_t>(points.size(), 1u << 16)), -1);
  for (const Eigen::Vector3d& q : points) Insert(KeyOf(q)).Add(q);
}

MomentGrid MomentGrid::Coarsened() const {
  MomentGrid g(2.0 * cell_);
  g.slots_.assign(SlotCount(keys_.size() / 4), -1);
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    const CellKey& k = keys_[i];
    g.Insert({FloorDiv2(k.x), FloorDiv2(k.y), FloorDiv2(k.z)}).AddScaled(moments_[i], 1.0);
  }
  return g;
}

CellKey MomentGrid::KeyOf(const Eigen::Vector3d& q) const {
  return {static_cast<std::int32_t>(std::floor(q.x() * inverse_cell_)),
          static_cast<std::int32_t>(std::floor(q.y() * inverse_cell_)),
          static_cast<std::int32_t>(std::floor(q.z() * inverse_cell_))};
}

std::size_t MomentGrid::IndexOf(const CellKey& key) const {
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t s = HashKey(key) & mask;; s = (s + 1) & mask) {
    const std::int32_t i = slots_[s];
    if (i < 0) return keys_.size();
    if (keys_[static_cast<std::size_t>(i)] == key) return static_cast<std::size_t>(i);
  }
}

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

void MomentGrid::Grow() {
  slots_.assign(2 * slots_.size(), -1);
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    std::size_t s = HashKey(keys_[i]) & mask;
    while (slots_[s] >= 0) s = (s + 1) & mask;
    slots_[s] = static_cast<std::int32_t>(i);
  }
}

Moments MomentGrid::BoxAround(const Eigen::Vector3d& q) const {
  const CellKey c = KeyOf(q);
  int lo[3] = {c.x, c.y, c.z};
  for (int a = 0; a < 3; ++a)  // the neighbour on the side nearer to q
    if (q(a) * inverse_cell_ - static_cast<double>(lo[a]) < 0.5) --lo[a];
  Moments m;
  for (int dx = 0; dx < 2; ++dx)
    for (int dy = 0; dy < 2; ++dy)
      for (int dz = 0; dz < 2; ++dz) {
        const Moments* cell = Find({lo[0] + dx, lo[1] + dy, lo[2] + dz});
        if (cell != nullptr) m.AddScaled(*cell, 1.0);
      }
  return m;
}

}  // namespace facet::classify::detail
