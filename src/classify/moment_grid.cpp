#include "detail/moment_grid.hpp"
#include "facet/search/radix_sort.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace facet::classify::detail {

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

constexpr std::uint64_t kAxisMask = (std::uint64_t{1} << kCellBits) - 1;

std::uint64_t Pack(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  return x << (2 * kCellBits) | y << kCellBits | z;
}

}  // namespace

std::uint64_t PackedCell(const Eigen::Vector3d& q, double inverse_cell) {
  return Pack(static_cast<std::uint64_t>(q.x() * inverse_cell), static_cast<std::uint64_t>(q.y() * inverse_cell),
              static_cast<std::uint64_t>(q.z() * inverse_cell));
}

MomentGrid::MomentGrid(const std::vector<Eigen::Vector3d>& points, double cell_m)
    : cell_(cell_m), inverse_cell_(1.0 / cell_m) {
  std::vector<std::uint64_t> keys(points.size());
  std::vector<std::uint32_t> order(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    keys[i] = PackedCell(points[i], inverse_cell_);
    order[i] = static_cast<std::uint32_t>(i);
  }
  search::StableSortByKey(keys, order);
  Collect(keys, order, points);
}

MomentGrid MomentGrid::Coarsened() const {
  // No sort: a coarse column (X, Y) is the merge of the (up to four) fine columns x >> 1 = X,
  // y >> 1 = Y, each sorted by z; the fine columns of rows 2X and 2X + 1 are adjacent and each
  // row's columns ascend in y, so the coarse cells come out in key order.
  MomentGrid g(2.0 * cell_);
  g.keys_.reserve(keys_.size());  // upper bounds: no regrowth (pages never written cost nothing)
  g.moments_.reserve(keys_.size());
  g.column_keys_.reserve(column_keys_.size());
  g.column_begin_.reserve(column_keys_.size() + 1);
  const auto x_of = [&](std::size_t c) { return column_keys_[c] >> kCellBits; };
  const auto y_of = [&](std::size_t c) { return column_keys_[c] & kAxisMask; };
  std::array<std::size_t, 4> at{}, end{};
  for (std::size_t c = 0; c < column_keys_.size();) {
    const std::uint64_t x_pair = x_of(c) >> 1;
    std::size_t mid = c;
    while (mid < column_keys_.size() && x_of(mid) == x_of(c)) ++mid;
    std::size_t stop = mid;
    while (stop < column_keys_.size() && (x_of(stop) >> 1) == x_pair) ++stop;
    for (std::size_t a = c, b = mid; a < mid || b < stop;) {
      const std::uint64_t y_pair = std::min(a < mid ? y_of(a) >> 1 : kAxisMask, b < stop ? y_of(b) >> 1 : kAxisMask);
      int runs = 0;
      for (; a < mid && (y_of(a) >> 1) == y_pair; ++a, ++runs) {
        at[runs] = column_begin_[a];
        end[runs] = column_begin_[a + 1];
      }
      for (; b < stop && (y_of(b) >> 1) == y_pair; ++b, ++runs) {
        at[runs] = column_begin_[b];
        end[runs] = column_begin_[b + 1];
      }
      g.column_keys_.push_back(x_pair << kCellBits | y_pair);
      g.column_begin_.push_back(static_cast<std::uint32_t>(g.keys_.size()));
      if (runs == 1) {  // one fine column (most on sparse scans): pairs of adjacent z, same sums
        for (std::size_t i = at[0]; i < end[0];) {
          const std::uint64_t z_pair = (keys_[i] & kAxisMask) >> 1;
          Moments m = moments_[i];
          for (++i; i < end[0] && ((keys_[i] & kAxisMask) >> 1) == z_pair; ++i) {
            m.n += moments_[i].n;
            m.sum += moments_[i].sum;
            m.sq += moments_[i].sq;
          }
          g.keys_.push_back(Pack(x_pair, y_pair, z_pair));
          g.moments_.push_back(m);
        }
        continue;
      }
      for (;;) {  // merge the runs by z >> 1
        std::uint64_t z_pair = kAxisMask;
        for (int r = 0; r < runs; ++r)
          if (at[r] < end[r]) z_pair = std::min(z_pair, (keys_[at[r]] & kAxisMask) >> 1);
        if (z_pair == kAxisMask) break;
        Moments m;
        for (int r = 0; r < runs; ++r)
          for (; at[r] < end[r] && ((keys_[at[r]] & kAxisMask) >> 1) == z_pair; ++at[r]) {
            m.n += moments_[at[r]].n;
            m.sum += moments_[at[r]].sum;
            m.sq += moments_[at[r]].sq;
          }
        g.keys_.push_back(Pack(x_pair, y_pair, z_pair));
        g.moments_.push_back(m);
      }
    }
    c = stop;
  }
  g.column_begin_.push_back(static_cast<std::uint32_t>(g.keys_.size()));
  g.IndexRows();
  return g;
}

void MomentGrid::Collect(const std::vector<std::uint64_t>& sorted_keys, const std::vector<std::uint32_t>& order,
                         const std::vector<Eigen::Vector3d>& points) {
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < sorted_keys.size(); ++i) distinct += (i == 0 || sorted_keys[i] != sorted_keys[i - 1]);
  keys_.reserve(distinct);
  moments_.reserve(distinct);
  for (std::size_t i = 0; i < sorted_keys.size(); ++i) {
    if (i == 0 || sorted_keys[i] != sorted_keys[i - 1]) {
      keys_.push_back(sorted_keys[i]);
      moments_.emplace_back();
      const std::uint64_t column = sorted_keys[i] >> kCellBits;
      if (column_keys_.empty() || column_keys_.back() != column) {
        column_keys_.push_back(column);
        column_begin_.push_back(static_cast<std::uint32_t>(keys_.size() - 1));
      }
    }
    moments_.back().Add(points[order[i]]);
  }
  column_begin_.push_back(static_cast<std::uint32_t>(keys_.size()));
  IndexRows();
}

void MomentGrid::IndexRows() {
  // Rows (one x): a dense index when the rows are not much sparser than the columns, so that a
  // block searches only its rows' columns.
  if (column_keys_.empty()) return;
  const std::uint64_t rows = (column_keys_.back() >> kCellBits) + 1;
  if (rows > 4 * column_keys_.size() + 1024) return;
  row_begin_.assign(rows + 1, 0);
  for (std::uint64_t c : column_keys_) ++row_begin_[(c >> kCellBits) + 1];
  for (std::size_t r = 1; r < row_begin_.size(); ++r) row_begin_[r] += row_begin_[r - 1];
}

std::array<std::int64_t, 3> MomentGrid::BlockCorner(const Eigen::Vector3d& q, int block) const {
  // round(q / cell − block / 2) per axis, >= −block for q >= 0
  const double shift = 0.5 - 0.5 * block;
  return {static_cast<std::int64_t>(std::floor(q.x() * inverse_cell_ + shift)),
          static_cast<std::int64_t>(std::floor(q.y() * inverse_cell_ + shift)),
          static_cast<std::int64_t>(std::floor(q.z() * inverse_cell_ + shift))};
}

std::uint64_t MomentGrid::BlockKey(const Eigen::Vector3d& q, int block) const {
  return BlockKeyOfCorner(BlockCorner(q, block), block);
}

std::uint64_t MomentGrid::BlockKeyOfCorner(const std::array<std::int64_t, 3>& lo, int block) {
  return Pack(static_cast<std::uint64_t>(lo[0] + block), static_cast<std::uint64_t>(lo[1] + block),
              static_cast<std::uint64_t>(lo[2] + block));
}

void MomentGrid::FindColumns(std::int64_t x0, std::int64_t y0, int block, BlockColumns& out) const {
  out.x0 = x0;
  out.y0 = y0;
  out.rows = 0;
  const auto ya = static_cast<std::uint64_t>(std::max<std::int64_t>(y0, 0));
  const auto yb = static_cast<std::uint64_t>(y0 + block);
  auto column = column_keys_.begin();
  for (std::int64_t x = std::max<std::int64_t>(x0, 0); x < x0 + block; ++x) {
    const std::uint64_t row = static_cast<std::uint64_t>(x) << kCellBits;
    auto row_end = column_keys_.end();
    if (!row_begin_.empty()) {  // the row's columns only
      if (static_cast<std::size_t>(x) + 1 >= row_begin_.size()) break;
      column = column_keys_.begin() + row_begin_[static_cast<std::size_t>(x)];
      row_end = column_keys_.begin() + row_begin_[static_cast<std::size_t>(x) + 1];
    }
    column = std::lower_bound(column, row_end, row | ya);  // rows ascend: search on from here
    auto stop = column;
    while (stop != row_end && *stop < (row | yb)) ++stop;
    out.first[out.rows] = static_cast<std::uint32_t>(column - column_keys_.begin());
    out.last[out.rows] = static_cast<std::uint32_t>(stop - column_keys_.begin());
    ++out.rows;
    column = stop;
  }
}

Moments MomentGrid::SumColumns(const BlockColumns& columns, std::int64_t z0, int block) const {
  const auto za = static_cast<std::uint64_t>(std::max<std::int64_t>(z0, 0));
  const auto zb = static_cast<std::uint64_t>(z0 + block);
  Moments m;
  for (int r = 0; r < columns.rows; ++r)
    for (std::uint32_t c = columns.first[r]; c < columns.last[r]; ++c) {
      const auto first = keys_.begin() + column_begin_[c], last = keys_.begin() + column_begin_[c + 1];
      const std::uint64_t base = column_keys_[c] << kCellBits;
      auto cell = last - first > 8 ? std::lower_bound(first, last, base | za) : first;
      for (; cell != last && *cell < (base | zb); ++cell)
        if (*cell >= (base | za)) m.AddScaled(moments_[static_cast<std::size_t>(cell - keys_.begin())], 1.0);
    }
  return m;
}

Moments MomentGrid::BoxAround(const Eigen::Vector3d& q, int block) const {
  const auto lo = BlockCorner(q, block);
  BlockColumns columns;
  FindColumns(lo[0], lo[1], block, columns);
  return SumColumns(columns, lo[2], block);
}

}  // namespace facet::classify::detail
