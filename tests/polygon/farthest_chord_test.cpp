// Douglas–Peucker's farthest-vertex step: the AVX version against the scalar one, bit for bit,
// and both against the first-on-ties rule vertex by vertex.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <span>
#include <stdexcept>
#include <vector>

#include "facet/polygon/simplify.hpp"

namespace facet::polygon {
namespace {

// Squared distance of p to segment a–b by the documented three cases, written apart from the
// kernels (the line case times 1 / |ab|², as they round it).
double SegmentDistance2(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a, ap = p - a;
  const double len2 = ab.squaredNorm();
  const double t = ap.dot(ab);
  if (len2 == 0.0 || t <= 0.0) return ap.squaredNorm();
  if (t >= len2) return (ap - ab).squaredNorm();  // p − b, rounded as the kernels do
  const double cross = ab.x() * ap.y() - ab.y() * ap.x();
  return cross * cross * (1.0 / len2);
}

struct PieceCounts {
  std::size_t pieces = 0, long_pieces = 0, tied = 0, tied_long = 0, wrapped = 0;
};

// Every piece (i, j) of `ring` in `pieces`: the instruction sets agree to the bit, and the
// index is the first vertex whose distance is the largest.
void CheckPieces(std::span<const Eigen::Vector2d> ring,
                 const std::vector<std::pair<std::size_t, std::size_t>>& pieces, PieceCounts& counts) {
  const std::size_t n = ring.size();
  for (const auto& [i, j] : pieces) {
    const FarthestVertex s = FarthestFromChord(ring, i, j, ChordIsa::kScalar);
    const FarthestVertex av = FarthestFromChord(ring, i, j, ChordIsa::kAvx);
    const FarthestVertex au = FarthestFromChord(ring, i, j, ChordIsa::kAuto);
    ASSERT_EQ(av.index, s.index) << "piece " << i << ", " << j << " of " << n;
    ASSERT_EQ(au.index, s.index) << "piece " << i << ", " << j << " of " << n;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(av.d2), std::bit_cast<std::uint64_t>(s.d2));
    ASSERT_EQ(std::bit_cast<std::uint64_t>(au.d2), std::bit_cast<std::uint64_t>(s.d2));
    if (j <= i + 1) {
      EXPECT_EQ(s.index, i);
      EXPECT_EQ(s.d2, -1.0);
      continue;
    }
    // The rule: the largest distance, the first vertex attaining it.
    const Eigen::Vector2d& a = ring[i % n];
    const Eigen::Vector2d& b = ring[j % n];
    double best = -1.0;
    std::size_t first = i, attained = 0;
    for (std::size_t k = i + 1; k < j; ++k) {
      const double d = SegmentDistance2(ring[k], a, b);
      if (d > best) {
        best = d;
        first = k;
        attained = 1;
      } else if (d == best) {
        ++attained;
      }
    }
    ASSERT_EQ(s.index, first) << "piece " << i << ", " << j << " of " << n;
    ASSERT_EQ(s.d2, best);
    const bool is_long = j - i - 1 >= 16;
    ++counts.pieces;
    counts.long_pieces += is_long ? 1 : 0;
    counts.tied += attained > 1 ? 1 : 0;
    counts.tied_long += attained > 1 && is_long ? 1 : 0;
    counts.wrapped += j == n ? 1 : 0;
  }
}

// Every piece length at a few starts, the wrapping pieces (j = n) and random ones.
std::vector<std::pair<std::size_t, std::size_t>> Pieces(std::size_t n, std::mt19937_64& rng) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i : {std::size_t{0}, std::size_t{1}, n / 3, n - 1})
    for (std::size_t j = i; j <= n; ++j) out.emplace_back(i, j);
  std::uniform_int_distribution<std::size_t> pick(0, n);
  for (int r = 0; r < 40; ++r) {
    std::size_t i = pick(rng), j = pick(rng);
    if (i > j) std::swap(i, j);
    out.emplace_back(i, j);
  }
  return out;
}

TEST(FarthestFromChord, VectorVersionsEqualTheScalarOneOnRandomRings) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  std::uniform_int_distribution<std::size_t> size(1, 90);
  PieceCounts counts;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::Vector2d> ring(size(rng));
    for (Eigen::Vector2d& p : ring) p = {coord(rng), coord(rng)};
    if (trial % 5 == 0 && ring.size() > 2) ring.back() = ring.front();  // closing chords of zero length
    if (trial % 7 == 0) {
      for (std::size_t k = 3; k < ring.size(); ++k) ring[k] = ring[k % 3];  // three points repeated
    }
    CheckPieces(ring, Pieces(ring.size(), rng), counts);
  }
  EXPECT_GT(counts.long_pieces, 10000u);
  EXPECT_GT(counts.wrapped, 500u);
  EXPECT_GT(counts.tied, 1000u);  // the repeated vertices tie
}

TEST(FarthestFromChord, VectorVersionsEqualTheScalarOneOnStaircaseRingsWithTies) {
  // Pixel-edge staircases (the traced outlines): integer corners, so many vertices lie at exactly
  // the same distance from a chord (before its start, past its end, or beside it).
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> step(1, 4);
  PieceCounts counts;
  for (int trial = 0; trial < 150; ++trial) {
    std::vector<Eigen::Vector2d> ring;
    int x = 0, y = 0;
    const int steps = 4 + trial % 40;
    const int run = trial % 3 == 0 ? 1 : step(rng);  // regular ones: every stair alike
    for (int k = 0; k < steps; ++k) {                // up and right, then back along a straight line
      x += run;
      ring.emplace_back(x, y);
      y += trial % 3 == 0 ? 1 : step(rng);
      ring.emplace_back(x, y);
    }
    for (int k = x - 1; k >= 0; --k) ring.emplace_back(k, y);  // the top edge, collinear vertices
    for (int k = y - 1; k > 0; --k) ring.emplace_back(0, k);   // the left edge, back to (0, 0)
    ring.emplace(ring.begin(), 0, 0);
    CheckPieces(ring, Pieces(ring.size(), rng), counts);
  }
  EXPECT_GT(counts.long_pieces, 10000u);
  EXPECT_GT(counts.tied_long, 2000u);
}

TEST(FarthestFromChord, DegeneratePieces) {
  // A point chord, all vertices equal (every one ties: the first wins), no interior vertex, an
  // empty ring.
  std::vector<Eigen::Vector2d> ring(37, Eigen::Vector2d(1.5, -2.0));
  for (const ChordIsa isa : {ChordIsa::kScalar, ChordIsa::kAvx, ChordIsa::kAuto}) {
    const FarthestVertex f = FarthestFromChord(ring, 0, ring.size(), isa);
    EXPECT_EQ(f.index, 1u);
    EXPECT_EQ(f.d2, 0.0);
    const FarthestVertex none = FarthestFromChord(ring, 4, 5, isa);
    EXPECT_EQ(none.index, 4u);
    EXPECT_EQ(none.d2, -1.0);
    EXPECT_EQ(FarthestFromChord({}, 0, 0, isa).index, 0u);
    EXPECT_EQ(FarthestFromChord(ring, 30, 2, isa).index, 30u);  // j before i: no interior vertex
    EXPECT_THROW(FarthestFromChord(ring, 0, ring.size() + 1, isa), std::invalid_argument);
  }
  // A point chord with the vertices around it: the farthest from the point, the first of two.
  std::vector<Eigen::Vector2d> star(12, Eigen::Vector2d(0.0, 0.0));
  for (std::size_t k = 1; k < 11; ++k) star[k] = {0.1 * static_cast<double>(k % 5), 0.0};
  for (const ChordIsa isa : {ChordIsa::kScalar, ChordIsa::kAvx}) {
    const FarthestVertex f = FarthestFromChord(star, 0, 11, isa);
    EXPECT_EQ(f.index, 4u);
    EXPECT_EQ(f.d2, 0.4 * 0.4);
  }
}

TEST(FarthestFromChord, TiesAcrossLanesGoToTheLowestIndex) {
  // Vertices 6 and 7 at the largest distance (and 20, in the scalar tail): AVX holds 6 in its third
  // lane and 7 in its second (lanes k, k+2, k+1, k+3); the answer is 6 for all.
  std::vector<Eigen::Vector2d> ring;
  ring.emplace_back(0.0, 0.0);
  for (int k = 1; k <= 20; ++k) ring.emplace_back(4.0 * k, k == 6 || k == 7 || k == 20 ? 3.0 : 1.0);
  ring.emplace_back(100.0, 0.0);
  for (const ChordIsa isa : {ChordIsa::kScalar, ChordIsa::kAvx, ChordIsa::kAuto}) {
    const FarthestVertex f = FarthestFromChord(ring, 0, 21, isa);
    EXPECT_EQ(f.index, 6u);
    EXPECT_EQ(f.d2, 9.0);
  }
}

}  // namespace
}  // namespace facet::polygon
