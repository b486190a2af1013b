// The vectorised raster pass of the cell grower (detail/cell_raster.hpp) against a plain scalar
// computation of the same sums, on frames with invalid pixels, partial cells and several strips.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "detail/cell_raster.hpp"
#include "synthetic_scene.hpp"

namespace facet {
namespace {

struct ReferenceSums {
  double n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  unsigned inner = 0, jumps = 0, left_pairs = 0, left_near = 0, top_pairs = 0, top_near = 0;
};

void ExpectRasterMatchesScalar(const PointCloud& cloud, std::uint32_t size, float delta) {
  const detail::CellLayout L = detail::CellLayout::Of(cloud.width, cloud.height, size);
  CellGrowWorkspace workspace;
  std::vector<std::uint32_t> labels;
  const float delta_sq = delta * delta;
  const std::size_t valid = detail::SumCells(cloud, L, delta_sq, workspace.buffers(), labels);
  EXPECT_EQ(valid, cloud.CountValid());
  const auto& pts = cloud.points;
  auto ok = [&](std::uint32_t u, std::uint32_t v) { return pts[v * L.width + u].allFinite(); };
  auto near = [&](std::uint32_t a, std::uint32_t b) { return (pts[a] - pts[b]).squaredNorm() < delta_sq; };
  for (std::uint32_t c = 0; c < L.count(); ++c) {
    ReferenceSums r;
    Eigen::Vector3f ref = Eigen::Vector3f::Zero();
    bool have_ref = false;
    for (std::uint32_t v = L.V0(c); v < L.V1(c); ++v)
      for (std::uint32_t u = L.U0(c); u < L.U1(c); ++u) {
        const std::uint32_t i = v * L.width + u;
        ASSERT_EQ(labels[i], ok(u, v) ? 0u : detail::kInvalidLabel);
        if (!ok(u, v)) continue;
        if (!have_ref) ref = pts[i], have_ref = true;
        const Eigen::Vector3d q = (pts[i] - ref).cast<double>();
        r.n += 1;
        r.sx += q.x(), r.sy += q.y(), r.sz += q.z();
        r.sxx += q.x() * q.x(), r.sxy += q.x() * q.y(), r.sxz += q.x() * q.z();
        r.syy += q.y() * q.y(), r.syz += q.y() * q.z(), r.szz += q.z() * q.z();
        if (u > 0 && ok(u - 1, v)) {
          const bool n = near(i, i - 1);
          if (u == L.U0(c)) {
            ++r.left_pairs, r.left_near += n;
          } else {
            ++r.inner, r.jumps += !n;
          }
        }
        if (v > 0 && ok(u, v - 1)) {
          const bool n = near(i, i - L.width);
          if (v == L.V0(c)) {
            ++r.top_pairs, r.top_near += n;
          } else {
            ++r.inner, r.jumps += !n;
          }
        }
      }
    const detail::RasterSums& s = workspace.buffers().sums[c];
    SCOPED_TRACE(::testing::Message()
                 << "cell " << c << " of " << L.cols << "x" << L.rows << ", size " << size);
    ASSERT_EQ(s.n, r.n);
    if (have_ref) {
      EXPECT_EQ(s.ref, ref);
    }
    auto expect_close = [](float got, double want) { EXPECT_NEAR(got, want, 1e-4 * (1.0 + std::abs(want))); };
    expect_close(s.sx, r.sx), expect_close(s.sy, r.sy), expect_close(s.sz, r.sz);
    expect_close(s.sxx, r.sxx), expect_close(s.sxy, r.sxy), expect_close(s.sxz, r.sxz);
    expect_close(s.syy, r.syy), expect_close(s.syz, r.syz), expect_close(s.szz, r.szz);
    EXPECT_EQ(s.inner_pairs, r.inner);
    EXPECT_EQ(s.jumps, r.jumps);
    EXPECT_EQ(s.left_pairs, r.left_pairs);
    EXPECT_EQ(s.left_near, r.left_near);
    EXPECT_EQ(s.top_pairs, r.top_pairs);
    EXPECT_EQ(s.top_near, r.top_near);
  }
}

TEST(CellRaster, SumsMatchAScalarReference) {
  // Outliers and dropouts give invalid pixels and depth jumps; 323×241 gives partial cells at the
  // right and bottom and three strips per cell row for every size (strips are ≤ 128 px).
  const auto frame =
      testing::Render(testing::RoomWithBox(0.65), 323, 241, 1.0, RangeNoiseModel::Kinect(), 0.05, 0.05, 7);
  for (std::uint32_t size : {8u, 4u, 5u, 16u}) ExpectRasterMatchesScalar(frame.cloud, size, 0.1f);
  // A δ near the noise: many pairs on either side of it.
  ExpectRasterMatchesScalar(frame.cloud, 8, 0.01f);
}

// The pass's float sums are exactly (bit for bit) the sums in its documented order: per pixel
// column of a cell, its rows top to bottom, then the columns left to right, each term
// (p − ref)·w with an invalid pixel as zeros of weight 0. Its SSE2 split and per-cell reduction
// must not change a bit of them (the labels of the cell grower depend on these bits).
void ExpectRasterIsTheColumnOrderFloatSum(const PointCloud& cloud, std::uint32_t size) {
  const detail::CellLayout L = detail::CellLayout::Of(cloud.width, cloud.height, size);
  CellGrowWorkspace workspace;
  std::vector<std::uint32_t> labels;
  detail::SumCells(cloud, L, 0.01f, workspace.buffers(), labels);
  for (std::uint32_t c = 0; c < L.count(); ++c) {
    Eigen::Vector3f ref = Eigen::Vector3f::Zero();
    bool have_ref = false;
    for (std::uint32_t v = L.V0(c); v < L.V1(c) && !have_ref; ++v)
      for (std::uint32_t u = L.U0(c); u < L.U1(c) && !have_ref; ++u)
        if (cloud.points[v * L.width + u].allFinite()) ref = cloud.points[v * L.width + u], have_ref = true;
    float cell[10] = {};  // n, sx, sy, sz, sxx, sxy, sxz, syy, syz, szz
    for (std::uint32_t u = L.U0(c); u < L.U1(c); ++u) {
      float col[10] = {};
      for (std::uint32_t v = L.V0(c); v < L.V1(c); ++v) {
        const Eigen::Vector3f& p = cloud.points[v * L.width + u];
        const bool ok = p.allFinite();
        const float w = ok ? 1.0f : 0.0f;
        const float dx = ((ok ? p.x() : 0.0f) - ref.x()) * w, dy = ((ok ? p.y() : 0.0f) - ref.y()) * w,
                    dz = ((ok ? p.z() : 0.0f) - ref.z()) * w;
        const float terms[10] = {w, dx, dy, dz, dx * dx, dx * dy, dx * dz, dy * dy, dy * dz, dz * dz};
        for (int k = 0; k < 10; ++k) col[k] += terms[k];
      }
      for (int k = 0; k < 10; ++k) cell[k] = u == L.U0(c) ? col[k] : cell[k] + col[k];
    }
    const detail::RasterSums& s = workspace.buffers().sums[c];
    const float got[10] = {s.n, s.sx, s.sy, s.sz, s.sxx, s.sxy, s.sxz, s.syy, s.syz, s.szz};
    for (int k = 0; k < 10; ++k)
      ASSERT_EQ(got[k], cell[k]) << "sum " << k << " of cell " << c << " of " << L.cols << "x" << L.rows
                                 << ", size " << size;
  }
}

TEST(CellRaster, SumsAreTheColumnOrderFloatSums) {
  // 323 px: strips of 128, 128 and 67 columns (four-pixel groups and a scalar tail in each).
  const auto frame =
      testing::Render(testing::RoomWithBox(0.65), 323, 241, 1.0, RangeNoiseModel::Kinect(), 0.05, 0.05, 7);
  for (std::uint32_t size : {8u, 4u, 5u, 16u, 2u}) ExpectRasterIsTheColumnOrderFloatSum(frame.cloud, size);
}

TEST(CellRaster, AllInvalidCellsAreEmpty) {
  PointCloud cloud = PointCloud::Organized(20, 10);
  for (auto& p : cloud.points) p = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  cloud.points[5 * 20 + 13] = Eigen::Vector3f(1.0f, 2.0f, 3.0f);  // one valid pixel, in cell (1, 0) of 8 px
  ExpectRasterMatchesScalar(cloud, 8, 0.1f);
}

// The per-pixel loop runs with AVX where the CPU has it: every field of every cell must be the
// baseline (SSE2) pass's bits, and the labels the same.
TEST(CellRaster, RuntimeIsaGivesTheBaselineBits) {
  const auto frame =
      testing::Render(testing::RoomWithBox(0.65), 323, 241, 1.0, RangeNoiseModel::Kinect(), 0.05, 0.05, 7);
  for (std::uint32_t size : {8u, 4u, 5u, 16u, 2u}) {
    const detail::CellLayout L = detail::CellLayout::Of(frame.cloud.width, frame.cloud.height, size);
    for (float delta : {0.1f, 0.01f}) {
      CellGrowWorkspace baseline, chosen;
      std::vector<std::uint32_t> baseline_labels, chosen_labels;
      const std::size_t n0 = detail::SumCells(frame.cloud, L, delta * delta, baseline.buffers(),
                                              baseline_labels, detail::RasterIsa::kBaseline);
      const std::size_t n1 = detail::SumCells(frame.cloud, L, delta * delta, chosen.buffers(), chosen_labels,
                                              detail::RasterIsa::kAuto);
      EXPECT_EQ(n0, n1);
      EXPECT_EQ(baseline_labels, chosen_labels);
      for (std::uint32_t c = 0; c < L.count(); ++c) {
        const detail::RasterSums& a = baseline.buffers().sums[c];
        const detail::RasterSums& b = chosen.buffers().sums[c];
        const float fa[13] = {a.ref.x(), a.ref.y(), a.ref.z(), a.n,   a.sx,  a.sy, a.sz,
                              a.sxx,     a.sxy,     a.sxz,     a.syy, a.syz, a.szz};
        const float fb[13] = {b.ref.x(), b.ref.y(), b.ref.z(), b.n,   b.sx,  b.sy, b.sz,
                              b.sxx,     b.sxy,     b.sxz,     b.syy, b.syz, b.szz};
        for (int k = 0; k < 13; ++k)
          ASSERT_EQ(std::bit_cast<std::uint32_t>(fa[k]), std::bit_cast<std::uint32_t>(fb[k]))
              << "field " << k << " of cell " << c << ", size " << size << ", delta " << delta;
        ASSERT_EQ(a.inner_pairs, b.inner_pairs) << "cell " << c;
        ASSERT_EQ(a.jumps, b.jumps) << "cell " << c;
        ASSERT_EQ(a.left_pairs, b.left_pairs) << "cell " << c;
        ASSERT_EQ(a.left_near, b.left_near) << "cell " << c;
        ASSERT_EQ(a.top_pairs, b.top_pairs) << "cell " << c;
        ASSERT_EQ(a.top_near, b.top_near) << "cell " << c;
      }
    }
  }
}

}  // namespace
}  // namespace facet
