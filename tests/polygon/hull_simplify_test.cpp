#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

#include "facet/polygon/convex_hull.hpp"
#include "facet/polygon/simplify.hpp"

namespace facet::polygon {
namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

TEST(GrahamScan, RandomPointsAreInsideAConvexCcwHull) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<Eigen::Vector2d> pts(3 + trial % 200);
    for (auto& p : pts) p = {n(rng) * 3.0, n(rng)};
    const ConvexHullResult r = GrahamScan(pts);
    ASSERT_EQ(r.status, HullStatus::kOk);
    const Ring2& h = r.hull;
    ASSERT_GE(h.size(), 3u);
    EXPECT_TRUE(IsValid({h, {}})) << ToString(FindDefect({h, {}}));
    for (std::size_t i = 0; i < h.size(); ++i)  // strictly convex, counter-clockwise
      ASSERT_GT(Cross(h[i], h[(i + 1) % h.size()], h[(i + 2) % h.size()]), 0.0);
    for (const auto& p : pts)
      for (std::size_t i = 0; i < h.size(); ++i) ASSERT_GE(Cross(h[i], h[(i + 1) % h.size()], p), -1e-9);
  }
}

TEST(GrahamScan, DegenerateInputsGiveAStatus) {
  EXPECT_EQ(GrahamScan({}).status, HullStatus::kTooFewPoints);
  EXPECT_EQ(GrahamScan({{0, 0}, {1, 1}}).status, HullStatus::kTooFewPoints);
  EXPECT_EQ(GrahamScan({{1, 1}, {1, 1}, {1, 1}, {1, 1}}).status, HullStatus::kTooFewPoints);
  EXPECT_EQ(GrahamScan({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {1, 1}}).status, HullStatus::kCollinear);
  EXPECT_EQ(GrahamScan({{0, 0}, {NAN, 1}, {2, 2}}).status, HullStatus::kTooFewPoints);
  const ConvexHullResult dup = GrahamScan({{0, 0}, {0, 0}, {1, 0}, {1, 0}, {0, 1}, {0, 1}});
  ASSERT_EQ(dup.status, HullStatus::kOk);
  EXPECT_EQ(dup.hull.size(), 3u);
  // Equal polar angles keep only the farthest point (algorithm 2, line 2).
  const ConvexHullResult sq = GrahamScan({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}});
  ASSERT_EQ(sq.status, HullStatus::kOk);
  EXPECT_EQ(sq.hull.size(), 4u);
  EXPECT_DOUBLE_EQ(SignedArea(sq.hull), 4.0);
}

TEST(Simplify, DouglasPeuckerKeepsFarVerticesAndValidity) {
  // A square with noisy edges: simplification with τ above the noise gives back the 4 corners.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);
  Ring2 ring;
  for (int i = 0; i < 100; ++i) ring.push_back({i * 0.01, noise(rng)});
  for (int i = 0; i < 100; ++i) ring.push_back({1.0 + noise(rng), i * 0.01});
  for (int i = 0; i < 100; ++i) ring.push_back({1.0 - i * 0.01, 1.0 + noise(rng)});
  for (int i = 0; i < 100; ++i) ring.push_back({noise(rng), 1.0 - i * 0.01});
  const Ring2 s = SimplifyRing(ring, 0.05);
  EXPECT_LE(s.size(), 6u);
  EXPECT_NEAR(SignedArea(s), 1.0, 0.05);
  // A thin comb: DP at a large tolerance would cross the teeth; the result stays valid.
  Ring2 comb{{0, 0}, {10, 0}, {10, 1}};
  for (int t = 9; t >= 1; --t) {
    comb.push_back({t + 0.6, 1});
    comb.push_back({t + 0.6, 0.2});
    comb.push_back({t + 0.4, 0.2});
    comb.push_back({t + 0.4, 1});
  }
  comb.push_back({0, 1});
  Polygon2 p{comb, {}};
  ASSERT_TRUE(IsValid(p));
  for (const double tol : {0.01, 0.1, 0.5, 0.9, 2.0, 5.0}) {
    const SimplifyResult r = SimplifyPolygon(p, tol);
    EXPECT_TRUE(IsValid(r.polygon)) << tol;
  }
  EXPECT_EQ(RemoveCollinear(Ring2{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 1}}).size(), 4u);
}

// Douglas–Peucker written out from its definition (recursive, one tolerance): the oracle for
// RingSimplifier's resumed recursion.
void ReferencePiece(const Ring2& r, std::size_t i, std::size_t j, double tol2, std::vector<char>& keep) {
  const std::size_t n = r.size();
  if (j <= i + 1) return;
  const Eigen::Vector2d a = r[i % n], ab = r[j % n] - a;
  const double len2 = ab.squaredNorm();
  double worst = -1.0;
  std::size_t worst_k = i;
  for (std::size_t k = i + 1; k < j; ++k) {
    const Eigen::Vector2d ap = r[k % n] - a;
    const double t = ap.dot(ab);
    const double cross = ab.x() * ap.y() - ab.y() * ap.x();
    const double d2 = (t <= 0.0 || len2 == 0.0) ? ap.squaredNorm()
                      : t >= len2               ? (ap - ab).squaredNorm()
                                                : cross * cross * (1.0 / len2);
    if (d2 > worst) {
      worst = d2;
      worst_k = k;
    }
  }
  if (worst <= tol2) return;
  keep[worst_k % n] = 1;
  ReferencePiece(r, i, worst_k, tol2, keep);
  ReferencePiece(r, worst_k, j, tol2, keep);
}

std::vector<std::size_t> ReferenceIndices(const Ring2& r, double tol) {
  const std::size_t n = r.size();
  std::size_t far = 1;
  for (std::size_t k = 1; k < n; ++k)
    if ((r[k] - r[0]).squaredNorm() > (r[far] - r[0]).squaredNorm()) far = k;
  std::vector<char> keep(n, 0);
  keep[0] = keep[far] = 1;
  const double tol2 = tol > 0.0 ? tol * tol : -1.0;
  ReferencePiece(r, 0, far, tol2, keep);
  ReferencePiece(r, far, n, tol2, keep);
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < n; ++k)
    if (keep[k]) out.push_back(k);
  return out;
}

TEST(Simplify, ResumedDouglasPeuckerEqualsAFreshOneAtEveryTolerance) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> step(-1.0, 1.0);
  std::size_t compared = 0, changed = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // A random star-shaped ring (radius noise on a circle): ragged, many vertices kept at small τ.
    const int n = 8 + trial * 3;
    Ring2 ring;
    for (int k = 0; k < n; ++k) {
      const double angle = 2.0 * 3.14159265358979 * k / n, radius = 10.0 + 2.0 * step(rng);
      ring.push_back({radius * std::cos(angle), radius * std::sin(angle)});
    }
    RingSimplifier simplifier{std::span<const Eigen::Vector2d>(ring)};
    std::size_t previous = 0;
    for (double tol = 4.0; tol > 1e-3; tol *= 0.5) {  // halving, as the outline's area guard does
      const std::vector<std::size_t> resumed = simplifier.Indices(tol);
      const std::vector<std::size_t> reference = ReferenceIndices(ring, tol);
      if (reference.size() >= 3) {
        ASSERT_EQ(resumed, reference) << "trial " << trial << " tol " << tol;
      } else {  // a third vertex is added to keep a ring
        ASSERT_EQ(resumed.size(), 3u);
      }
      ASSERT_EQ(resumed, SimplifyRingIndices(ring, tol));
      ASSERT_GE(resumed.size(), previous);  // a smaller τ keeps at least as many vertices
      changed += resumed.size() > previous ? 1 : 0;
      previous = resumed.size();
      ++compared;
    }
    // A larger τ again starts over: the same answer as a fresh simplifier.
    EXPECT_EQ(simplifier.Indices(2.0), ReferenceIndices(ring, 2.0).size() >= 3
                                           ? ReferenceIndices(ring, 2.0)
                                           : SimplifyRingIndices(ring, 2.0));
    EXPECT_EQ(simplifier.Indices(0.0).size(), ring.size());  // τ = 0 keeps every vertex
  }
  EXPECT_GT(compared, 2000u);
  EXPECT_GT(changed, 1000u);  // the halvings did refine the result
}

// Pixel-staircase rings (the traced outlines' kind): lattice corners, many exact ties in the
// farthest-vertex search, long pieces where the chunk bounds skip most of the ring. The resumed,
// chunk-bounded search must still pick the same vertex as the plain recursion, at every τ.
TEST(Simplify, ChunkBoundedSearchEqualsThePlainOneOnStaircaseRings) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> radius_noise(-2, 2);
  std::size_t compared = 0, long_rings = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // A star of integer radii, each step turned into an x-then-y staircase of unit pixel edges.
    const int spokes = 6 + trial % 60;
    std::vector<Eigen::Vector2i> star;
    for (int k = 0; k < spokes; ++k) {
      const double angle = 2.0 * 3.14159265358979 * k / spokes;
      const double radius = 20.0 + trial % 40 + radius_noise(rng);
      star.push_back({static_cast<int>(std::lround(radius * std::cos(angle))),
                      static_cast<int>(std::lround(radius * std::sin(angle)))});
    }
    Ring2 ring;
    auto add = [&ring](int x, int y) {
      const Eigen::Vector2d p(x, y);
      if (ring.empty() || ring.back() != p) ring.push_back(p);
    };
    for (int k = 0; k < spokes; ++k) {
      Eigen::Vector2i p = star[static_cast<std::size_t>(k)];
      const Eigen::Vector2i q = star[static_cast<std::size_t>((k + 1) % spokes)];
      while (p != q) {  // alternate unit steps in x and y: corners at every turn
        if (p.x() != q.x()) {
          p.x() += p.x() < q.x() ? 1 : -1;
          add(p.x(), p.y());
        }
        if (p.y() != q.y()) {
          p.y() += p.y() < q.y() ? 1 : -1;
          add(p.x(), p.y());
        }
      }
    }
    if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    ASSERT_GE(ring.size(), 8u);
    long_rings += ring.size() >= 200 ? 1 : 0;
    RingSimplifier simplifier{std::span<const Eigen::Vector2d>(ring)};
    for (double tol = 8.0; tol > 0.1; tol *= 0.5) {
      const std::vector<std::size_t> reference = ReferenceIndices(ring, tol);
      if (reference.size() < 3) continue;
      ASSERT_EQ(simplifier.Indices(tol), reference) << "trial " << trial << " tol " << tol;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1500u);
  EXPECT_GT(long_rings, 100u);
}

// Split(first) refines one piece only: the next Indices(τ) keeps what it kept, the piece's
// farthest vertex, and what Douglas–Peucker at τ keeps inside the two halves; nothing elsewhere.
TEST(Simplify, SplitRefinesOnlyThatPiece) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> step(-1.0, 1.0);
  std::size_t splits = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 40 + trial * 5;
    Ring2 ring;
    for (int k = 0; k < n; ++k) {
      const double angle = 2.0 * 3.14159265358979 * k / n, radius = 20.0 + 2.0 * step(rng);
      ring.push_back({radius * std::cos(angle), radius * std::sin(angle)});
    }
    const double tol = 1.5;
    RingSimplifier simplifier{std::span<const Eigen::Vector2d>(ring)};
    std::vector<std::size_t> kept = simplifier.Indices(tol);
    ASSERT_EQ(kept, ReferenceIndices(ring, tol));
    for (int round = 0; round < 3; ++round) {
      // The longest piece (ties: the first), wrapping from the last kept vertex to vertex 0 + n.
      std::size_t e = 0, longest = 0;
      for (std::size_t j = 0; j < kept.size(); ++j) {
        const std::size_t last = j + 1 < kept.size() ? kept[j + 1] : kept[0] + ring.size();
        if (last - kept[j] > longest) std::tie(e, longest) = std::pair{j, last - kept[j]};
      }
      if (longest < 2) break;
      const std::size_t first = kept[e], last = first + longest;
      std::vector<char> expected(ring.size(), 0);
      for (const std::size_t k : kept) expected[k] = 1;
      // The piece's farthest vertex (the first on ties), then the recursion at τ in both halves.
      std::size_t worst = first;
      double worst_d2 = -1.0;
      const Eigen::Vector2d a = ring[first % ring.size()], ab = ring[last % ring.size()] - a;
      for (std::size_t k = first + 1; k < last; ++k) {
        const Eigen::Vector2d ap = ring[k % ring.size()] - a;
        const double t = ap.dot(ab), len2 = ab.squaredNorm();
        const double cross = ab.x() * ap.y() - ab.y() * ap.x();
        const double d2 = (t <= 0.0 || len2 == 0.0) ? ap.squaredNorm()
                          : t >= len2               ? (ap - ab).squaredNorm()
                                                    : cross * cross * (1.0 / len2);
        if (d2 > worst_d2) std::tie(worst, worst_d2) = std::pair{k, d2};
      }
      expected[worst % ring.size()] = 1;
      ReferencePiece(ring, first, worst, tol * tol, expected);
      ReferencePiece(ring, worst, last, tol * tol, expected);
      ASSERT_TRUE(simplifier.Split(first));
      kept = simplifier.Indices(tol);
      std::vector<std::size_t> want;
      for (std::size_t k = 0; k < ring.size(); ++k)
        if (expected[k]) want.push_back(k);
      ASSERT_EQ(kept, want) << "trial " << trial << " round " << round;
      ++splits;
    }
    // An edge between consecutive ring vertices is no piece: nothing to split.
    for (std::size_t j = 0; j + 1 < kept.size(); ++j)
      if (kept[j + 1] == kept[j] + 1) {
        EXPECT_FALSE(simplifier.Split(kept[j]));
      }
    // A smaller τ continues from the split state: a superset of the fresh answer at that τ.
    const std::vector<std::size_t> finer = simplifier.Indices(0.5 * tol),
                                   fresh = ReferenceIndices(ring, 0.5 * tol);
    EXPECT_TRUE(std::includes(finer.begin(), finer.end(), fresh.begin(), fresh.end()));
  }
  EXPECT_GT(splits, 250u);
}

}  // namespace
}  // namespace facet::polygon
