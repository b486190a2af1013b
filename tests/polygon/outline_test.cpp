#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "facet/polygon/convex_hull.hpp"
#include "facet/polygon/outline.hpp"
#include "synthetic.hpp"

namespace facet::polygon {
namespace {

std::size_t CountLabel(const std::vector<std::uint32_t>& labels, std::uint32_t l) {
  return static_cast<std::size_t>(std::count(labels.begin(), labels.end(), l));
}

TEST(PlaneFrame, Seed000RotationIsRightHandedAndInvertible) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    Eigen::Vector3d normal(n(rng), n(rng), n(rng));
    if (t == 0) normal = Eigen::Vector3d::UnitZ();
    if (t == 1) normal = -Eigen::Vector3d::UnitZ();
    const Plane plane = Plane::FromPointNormal(Eigen::Vector3d(n(rng), n(rng), n(rng)), normal);
    const PlaneFrame f = PlaneFrame::Of(plane);
    EXPECT_NEAR(f.axis_u.cross(f.axis_v).dot(plane.normal), 1.0, 1e-12);
    EXPECT_NEAR(f.axis_u.dot(plane.normal), 0.0, 1e-12);
    EXPECT_NEAR(plane.SignedDistance(f.origin), 0.0, 1e-12);
    const Eigen::Vector2d uv(n(rng), n(rng));
    EXPECT_NEAR((f.ToPlane(f.ToWorld(uv)) - uv).norm(), 0.0, 1e-12);
  }
}

// A fronto-parallel plane: pixel footprints are squares of side distance / f.
TEST(Outline, RectangleRegionHasTheAreaOfItsPixels) {
  const Plane plane{Eigen::Vector3d(0, 0, -1), 3.0};
  const PointCloud cloud = testing::PlaneCloud(80, 60, plane);
  std::vector<std::uint32_t> labels(cloud.size(), 0);
  for (std::uint32_t v = 10; v < 40; ++v)
    for (std::uint32_t u = 20; u < 70; ++u) labels[cloud.Index(u, v)] = 1;
  OutlineConfig exact;
  exact.noise_tolerance = false;
  exact.simplify_pixels = 0.0;
  exact.simplify_sigmas = 0.0;
  const OutlineResult r = ExtractOutlines(cloud, labels, {plane}, exact);
  ASSERT_EQ(r.regions.size(), 1u);
  ASSERT_EQ(r.regions[0].status, OutlineStatus::kOk);
  ASSERT_EQ(r.regions[0].polygons.size(), 1u);
  const Polygon2& p = r.regions[0].polygons[0].polygon;
  const double px2 = 9.0 / (cloud.intrinsics->fx * cloud.intrinsics->fy);
  // The outline runs along the pixel edges: the four corners of the block, its area exactly.
  EXPECT_NEAR(Area(p), 50.0 * 30.0 * px2, 1e-6);
  EXPECT_EQ(p.outer.size(), 4u);
  EXPECT_TRUE(p.holes.empty());
  // Default simplification (τ = 1 px, edges refitted) stays within 3 % on this small region.
  const OutlineResult simplified = ExtractOutlines(cloud, labels, {plane});
  const Polygon2& s = simplified.regions[0].polygons[0].polygon;
  EXPECT_LE(s.outer.size(), 8u);
  EXPECT_NEAR(Area(s), Area(p), 0.03 * Area(p));
}

// Thousands of random regions with holes, with a camera model, without (a pinhole fitted to the
// points) and without a pinhole cloud (lateral noise: rays from the points), with noise along the
// rays: every output polygon is valid and every region with points has a status ok.
TEST(Outline, RandomBlobsGiveValidPolygons) {
  std::mt19937_64 rng(1);
  const Plane plane = Plane::FromPointNormal({0, 0, 2.5}, Eigen::Vector3d(0.3, -0.2, -1.0));
  std::size_t polygons = 0, holes = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const bool intrinsics = trial % 2 == 0;
    const double noise = trial % 4 < 2 ? 0.0 : 0.01;
    const double lateral = trial % 4 == 3 ? 0.004 : 0.0;  // about 0.1 px: no pinhole fits
    const PointCloud cloud = testing::PlaneCloud(60, 40, plane, intrinsics, noise, trial, lateral);
    const auto labels = testing::RandomBlobs(60, 40, 4, rng);
    OutlineConfig config;
    config.min_polygon_area_m2 = 0.0;
    config.min_hole_area_m2 = 0.0;
    const OutlineResult r = ExtractOutlines(cloud, labels, {plane, plane, plane, plane}, config);
    for (const RegionOutline& region : r.regions) {
      for (const PlanarPolygon& p : region.polygons) {
        ++polygons;
        holes += p.polygon.holes.size();
        ASSERT_TRUE(IsValid(p.polygon)) << ToString(FindDefect(p.polygon)) << " trial " << trial;
      }
      const std::size_t n = CountLabel(labels, region.plane_id);
      if (n == 0) {
        EXPECT_EQ(region.status, OutlineStatus::kNoPoints);
      } else if (n >= 3) {
        EXPECT_EQ(region.status, OutlineStatus::kOk) << ToString(region.status);
      }
    }
  }
  EXPECT_GT(polygons, 2000u);
  EXPECT_GT(holes, 300u);
}

// An organized cloud without intrinsics that is a pinhole back-projection gets the pinhole fitted
// to its points: the same outlines as with the camera model (areas within 1e-6); with lateral
// noise no pinhole fits and the rays come from the points: still every pixel's footprint, close.
TEST(Outline, PinholeFittedToACloudWithoutIntrinsics) {
  const Plane plane = Plane::FromPointNormal({0, 0, 2.5}, Eigen::Vector3d(0.3, -0.2, -1.0));
  std::mt19937_64 rng(7);
  OutlineConfig exact;
  exact.noise_tolerance = false;
  exact.simplify_pixels = 0.0;
  exact.min_polygon_area_m2 = 0.0;
  exact.min_hole_area_m2 = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto labels = testing::RandomBlobs(80, 60, 3, rng);
    const std::vector<Plane> planes(3, plane);
    const PointCloud with = testing::PlaneCloud(80, 60, plane, true, 0.01, trial);
    const PointCloud without = testing::PlaneCloud(80, 60, plane, false, 0.01, trial);
    const PointCloud lateral = testing::PlaneCloud(80, 60, plane, false, 0.0, trial, 0.004);
    // A sensor orientation the points were never rotated by (as PCL grabber files carry:
    // VIEWPOINT 0 0 0 0 1 0 0): the pinhole is fitted in the cloud's own axes.
    PointCloud flipped = without;
    flipped.sensor_pose.rotation = Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0);
    const auto a = ExtractOutlines(with, labels, planes, exact).AllPolygons();
    const auto b = ExtractOutlines(without, labels, planes, exact).AllPolygons();
    const auto c = ExtractOutlines(lateral, labels, planes, exact).AllPolygons();
    const auto f = ExtractOutlines(flipped, labels, planes, exact).AllPolygons();
    ASSERT_EQ(a.size(), b.size()) << "trial " << trial;
    ASSERT_EQ(a.size(), f.size()) << "trial " << trial;
    double area_a = 0.0, area_c = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_NEAR(Area(a[k].polygon), Area(b[k].polygon), 1e-6 * Area(a[k].polygon) + 1e-12) << "trial " << trial;
      EXPECT_NEAR(Area(a[k].polygon), Area(f[k].polygon), 1e-6 * Area(a[k].polygon) + 1e-12) << "trial " << trial;
      EXPECT_EQ(a[k].polygon.outer.size(), b[k].polygon.outer.size());
      EXPECT_EQ(a[k].polygon.outer.size(), f[k].polygon.outer.size());
      area_a += Area(a[k].polygon);
    }
    for (const PlanarPolygon& p : c) {
      ASSERT_TRUE(IsValid(p.polygon));
      area_c += Area(p.polygon);
    }
    EXPECT_NEAR(area_c, area_a, 0.02 * area_a) << "trial " << trial;
    // The default area filters (rings below them dropped before lifting, by their bounding box:
    // exactly with the camera model, at half the filter with interpolated rays): valid polygons,
    // none below the polygon filter, the same total area within 2 % either way.
    const OutlineConfig defaults;
    const auto da = ExtractOutlines(with, labels, planes).AllPolygons();
    const auto dc = ExtractOutlines(lateral, labels, planes).AllPolygons();
    double total_a = 0.0, total_c = 0.0;
    for (const auto* set : {&da, &dc})
      for (const PlanarPolygon& p : *set) {
        ASSERT_TRUE(IsValid(p.polygon)) << "trial " << trial;
        EXPECT_GE(Area(p.polygon), 0.98 * defaults.min_polygon_area_m2);  // the area guard: within 1 %
        (set == &da ? total_a : total_c) += Area(p.polygon);
      }
    EXPECT_NEAR(total_c, total_a, 0.02 * total_a) << "trial " << trial;
  }
}

// Specks below the area filters (one-pixel dropouts inside a region, stray pixels of its label
// outside it) are skipped before lifting, most of them by a bound of the plane area per pixel over
// the region's box: on a tilted plane (pixel areas vary across the image) the outline is the one
// of the clean labels, vertex for vertex, and a hole just above the hole filter stays.
TEST(Outline, SpecksBelowTheAreaFiltersLeaveTheOutline) {
  const Plane plane = Plane::FromPointNormal({0, 0, 2.5}, Eigen::Vector3d(0.4, -0.3, -1.0));
  const PointCloud cloud = testing::PlaneCloud(160, 120, plane);
  std::vector<std::uint32_t> clean(cloud.size(), 0);
  for (std::uint32_t v = 20; v < 100; ++v)
    for (std::uint32_t u = 15; u < 140; ++u) clean[cloud.Index(u, v)] = 1;
  for (std::uint32_t v = 30; v < 36; ++v)  // a 6×6 hole near the far corner (smallest pixels)
    for (std::uint32_t u = 120; u < 126; ++u) clean[cloud.Index(u, v)] = 0;
  OutlineConfig unfiltered;
  unfiltered.min_polygon_area_m2 = 0.0;
  unfiltered.min_hole_area_m2 = 0.0;
  const auto reference = ExtractOutlines(cloud, clean, {plane}, unfiltered).AllPolygons();
  ASSERT_EQ(reference.size(), 1u);
  ASSERT_EQ(reference[0].polygon.holes.size(), 1u);
  const double hole_area = std::abs(SignedArea(reference[0].polygon.holes[0]));
  OutlineConfig config;
  config.min_hole_area_m2 = 0.8 * hole_area;  // the 6×6 hole stays, a 1-pixel speck cannot
  config.min_polygon_area_m2 = 0.8 * hole_area;
  std::vector<std::uint32_t> specked = clean;
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::uint32_t> uu(0, 159), vv(0, 119);
  std::size_t dropouts = 0, strays = 0;
  while (dropouts < 60 || strays < 40) {
    const std::uint32_t u = uu(rng), v = vv(rng);
    const bool inside = u > 16 && u < 138 && v > 21 && v < 98 && !(u >= 118 && u < 128 && v >= 28 && v < 38);
    const bool outside = u < 13 || u > 141 || v < 18 || v > 101;
    if (inside && dropouts < 60) {
      specked[cloud.Index(u, v)] = 0;
      ++dropouts;
    } else if (outside && strays < 40) {
      specked[cloud.Index(u, v)] = 1;
      ++strays;
    }
  }
  const auto expected = ExtractOutlines(cloud, clean, {plane}, config).AllPolygons();
  const auto got = ExtractOutlines(cloud, specked, {plane}, config).AllPolygons();
  ASSERT_EQ(expected.size(), 1u);
  ASSERT_EQ(got.size(), 1u);
  ASSERT_EQ(got[0].polygon.holes.size(), 1u);
  ASSERT_EQ(got[0].polygon.outer.size(), expected[0].polygon.outer.size());
  for (std::size_t k = 0; k < got[0].polygon.outer.size(); ++k)
    EXPECT_EQ(got[0].polygon.outer[k], expected[0].polygon.outer[k]) << k;
  ASSERT_EQ(got[0].polygon.holes[0].size(), expected[0].polygon.holes[0].size());
  EXPECT_NEAR(Area(got[0].polygon), Area(expected[0].polygon), 1e-12);
  // With the hole filter above the hole's area, it is filled.
  config.min_hole_area_m2 = 1.25 * hole_area;
  const auto filled = ExtractOutlines(cloud, specked, {plane}, config).AllPolygons();
  ASSERT_EQ(filled.size(), 1u);
  EXPECT_TRUE(filled[0].polygon.holes.empty());
}

// The sensor model's τ (NoiseTolerancePixels) against the error budget written out in metres: a
// camera of α rad/px at range r looking at a plane under incidence θ.
TEST(NoiseTolerance, FollowsThePixelFootprintAndTheRangeNoise) {
  const OutlineConfig tof;  // σ(r) of a time-of-flight camera: 4 mm + 0.002·r
  const double alpha = 0.004, r = 3.0;
  auto tau = [&](double theta, const OutlineConfig& c) {
    const double mean_footprint = alpha * r / std::sqrt(std::cos(theta));  // √(pixel area on the plane)
    return NoiseTolerancePixels(r, std::cos(theta), mean_footprint, c);
  };
  // Frontal: the range noise lies along the normal, τ is one pixel footprint.
  EXPECT_NEAR(tau(0.0, tof), tof.footprint_pixels, 1e-12);
  for (const double deg : {20.0, 45.0, 60.0, 75.0}) {
    const double theta = deg * M_PI / 180.0;
    const double along_tilt = alpha * r / std::cos(theta);  // [m] one pixel on the plane, along the tilt
    const double sigma = 0.004 + 0.002 * r;
    const double e = std::hypot(tof.footprint_pixels * along_tilt, sigma * std::sin(theta));  // [m]
    EXPECT_NEAR(tau(theta, tof), e / along_tilt, 1e-9) << deg;
    EXPECT_GT(tau(theta, tof), tof.footprint_pixels) << deg;
  }
  // A noisier sensor (Kinect-class σ(3 m) = 15 mm against 10 mm) gets a larger τ.
  OutlineConfig kinect;
  kinect.noise = RangeNoiseModel::Kinect();
  EXPECT_GT(tau(M_PI / 4, kinect), tau(M_PI / 4, tof));
  // The cap, and inputs that say nothing: one footprint.
  OutlineConfig loud;
  loud.noise = {1.0, 0.0, 0.0};
  EXPECT_EQ(tau(M_PI / 4, loud), loud.max_simplify_pixels);
  EXPECT_EQ(NoiseTolerancePixels(std::nan(""), 1.0, 0.01, tof), tof.footprint_pixels);
  EXPECT_EQ(NoiseTolerancePixels(3.0, 0.5, 0.0, tof), tof.footprint_pixels);
  // Bad configurations name the field.
  OutlineConfig bad;
  bad.footprint_pixels = 0.0;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
  bad = {};
  bad.max_simplify_pixels = 0.5;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
  bad = {};
  bad.noise = {0.0, 0.0, 0.0};
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

// Traced outlines get the sensor model's τ per polygon: one footprint on a plane facing the
// camera, more on a tilted one (range noise in the plane), simplify_pixels when it is turned off.
TEST(NoiseTolerance, TracedOutlinesUseIt) {
  auto region_tau = [](const Plane& plane, const OutlineConfig& config) {
    const PointCloud cloud = testing::PlaneCloud(80, 60, plane);
    std::vector<std::uint32_t> labels(cloud.size(), 0);
    for (std::uint32_t v = 20; v < 40; ++v)
      for (std::uint32_t u = 30; u < 50; ++u) labels[cloud.Index(u, v)] = 1;
    const OutlineResult r = ExtractOutlines(cloud, labels, {plane}, config);
    EXPECT_EQ(r.regions[0].status, OutlineStatus::kOk);
    return r.regions[0].tolerance;
  };
  const Plane facing{Eigen::Vector3d(0, 0, -1), 2.0};
  const Plane tilted = Plane::FromPointNormal({0, 0, 2.0}, Eigen::Vector3d(0.0, std::sin(1.1), -std::cos(1.1)));
  const OutlineConfig defaults;
  EXPECT_NEAR(region_tau(facing, defaults), defaults.footprint_pixels, 0.01);
  // This 80×60 camera has 13 mrad pixels (≈ 3 cm at 2.3 m): a 3 cm σ makes the term visible.
  OutlineConfig noisy;
  noisy.noise = {0.03, 0.0, 0.0};
  EXPECT_NEAR(region_tau(facing, noisy), noisy.footprint_pixels, 0.01);
  const double t = region_tau(tilted, noisy);
  EXPECT_GT(t, noisy.footprint_pixels + 0.05);
  EXPECT_LE(t, noisy.max_simplify_pixels);
  EXPECT_GT(t, region_tau(tilted, defaults));
  OutlineConfig fixed;
  fixed.noise_tolerance = false;
  fixed.simplify_pixels = 2.5;
  EXPECT_EQ(region_tau(tilted, fixed), 2.5);
}

// The statistics computed beforehand give the same outlines; statistics of other planes throw.
TEST(Outline, PrecomputedRegionStatistics) {
  std::mt19937_64 rng(3);
  const Plane plane = Plane::FromPointNormal({0, 0, 2.5}, Eigen::Vector3d(0.3, -0.2, -1.0));
  PointCloud cloud = testing::PlaneCloud(60, 40, plane, true, 0.01, 3);
  const auto labels = testing::RandomBlobs(60, 40, 3, rng);
  const std::vector<Plane> planes(3, plane);
  const RegionStatistics stats = ComputeRegionStatistics(cloud, labels, planes);
  ASSERT_EQ(stats.point_count.size(), 4u);
  EXPECT_TRUE(stats.all_usable);
  for (std::uint32_t l = 1; l <= 3; ++l) {
    EXPECT_EQ(stats.point_count[l], CountLabel(labels, l));
    if (stats.point_count[l] > 0) {
      EXPECT_GT(stats.rms_plane_distance_m[l], 0.001);  // noise of 1 cm along the rays
      EXPECT_LT(stats.rms_plane_distance_m[l], 0.02);
    }
  }
  const OutlineResult a = ExtractOutlines(cloud, labels, planes);
  const OutlineResult b = ExtractOutlines(cloud, labels, planes, stats);
  ASSERT_EQ(a.AllPolygons().size(), b.AllPolygons().size());
  for (std::size_t k = 0; k < a.regions.size(); ++k) {
    EXPECT_EQ(a.regions[k].status, b.regions[k].status);
    EXPECT_EQ(a.regions[k].point_count, b.regions[k].point_count);
    EXPECT_DOUBLE_EQ(a.regions[k].rms_plane_distance_m, b.regions[k].rms_plane_distance_m);
  }
  EXPECT_THROW(ExtractOutlines(cloud, labels, {plane}, stats), std::invalid_argument);
  // A NaN point with a label: not counted, not usable.
  std::vector<std::uint32_t> one(cloud.size(), 0);
  one[0] = one[1] = 1;
  cloud.points[0] = Eigen::Vector3f(NAN, 0, 0);
  const RegionStatistics nan = ComputeRegionStatistics(cloud, one, {plane});
  EXPECT_FALSE(nan.all_usable);
  EXPECT_EQ(nan.point_count[1], 1u);
}

TEST(Outline, RandomPointSetsGiveValidPolygons) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t polygons = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    std::vector<Eigen::Vector2d> pts;
    const int n = 3 + trial % 400;
    const double hole_r = trial % 3 == 0 ? 0.5 : 0.0;
    while (static_cast<int>(pts.size()) < n) {
      const Eigen::Vector2d p(u(rng) * (1 + trial % 5), u(rng));
      if (p.norm() >= hole_r) pts.push_back(p + Eigen::Vector2d(1e3 * (trial % 7), 0));
    }
    OutlineConfig config;
    config.min_polygon_area_m2 = 0.0;
    config.min_hole_area_m2 = 0.0;
    const PointSetOutline o = OutlinePointSet(pts, config);
    for (const Polygon2& p : o.polygons) {
      ++polygons;
      ASSERT_TRUE(IsValid(p)) << ToString(FindDefect(p));
    }
  }
  EXPECT_GT(polygons, 1000u);
}

TEST(Outline, UnorganizedRectangleAreaIsClose) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d p(2.0 * u(rng), 1.0 * u(rng));
    if ((p - Eigen::Vector2d(1.0, 0.5)).norm() > 0.25) pts.push_back(p);  // a round hole
  }
  const PointSetOutline o = OutlinePointSet(pts);
  ASSERT_EQ(o.status, OutlineStatus::kOk);
  ASSERT_EQ(o.polygons.size(), 1u);
  EXPECT_EQ(o.polygons[0].holes.size(), 1u);
  const double truth = 2.0 - M_PI * 0.25 * 0.25;
  EXPECT_NEAR(Area(o.polygons[0]), truth, 0.03 * truth);
}

TEST(Outline, DegenerateRegionsGiveAStatus) {
  const Plane plane{Eigen::Vector3d(0, 0, 1), 0.0};
  PointCloud cloud = PointCloud::Unorganized(9);
  std::vector<std::uint32_t> labels(9, 0);
  // Region 1: all on a line; 2: one point; 3: two points; 4: duplicates of one point; 5: no
  // points; 6: huge coordinates; 7: a NaN plane.
  for (int i = 0; i < 3; ++i) {
    cloud.points[i] = Eigen::Vector3f(static_cast<float>(i), static_cast<float>(i), 0.0f);
    labels[i] = 1;
  }
  cloud.points[3] = {1, 2, 0};
  labels[3] = 2;
  cloud.points[4] = {5, 5, 0};
  cloud.points[5] = {5, 5, 0};
  labels[4] = labels[5] = 4;
  cloud.points[6] = {3e38f, 3e38f, 0};
  cloud.points[7] = {-3e38f, 3e38f, 0};
  cloud.points[8] = {0, -3e38f, 0};
  labels[6] = labels[7] = labels[8] = 6;
  std::vector<Plane> planes(7, plane);
  planes[6].normal = Eigen::Vector3d(NAN, 0, 0);
  for (const OutlineMethod m : {OutlineMethod::kConcave, OutlineMethod::kConvex}) {
    OutlineConfig config;
    config.method = m;
    const OutlineResult r = ExtractOutlines(cloud, labels, planes, config);
    EXPECT_EQ(r.regions[0].status, OutlineStatus::kCollinear);
    EXPECT_EQ(r.regions[1].status, OutlineStatus::kTooFewPoints);
    EXPECT_EQ(r.regions[2].status, OutlineStatus::kNoPoints);
    EXPECT_EQ(r.regions[3].status, OutlineStatus::kTooFewPoints);
    EXPECT_EQ(r.regions[4].status, OutlineStatus::kNoPoints);
    // Huge coordinates: a valid polygon or a status, never an invalid polygon.
    for (const PlanarPolygon& p : r.regions[5].polygons) EXPECT_TRUE(IsValid(p.polygon));
    EXPECT_EQ(r.regions[6].status, OutlineStatus::kBadPlane);
    for (int k : {0, 1, 2, 3, 4, 6}) EXPECT_TRUE(r.regions[k].polygons.empty());
  }
  // Many duplicates of three points, far from the origin: a valid (tiny) triangle or a status.
  PointCloud dup = PointCloud::Unorganized(300);
  for (std::size_t i = 0; i < 300; ++i) dup.points[i] = Eigen::Vector3f(1e6f + static_cast<float>(i % 3), 2e6f + static_cast<float>(i % 3 == 1), 0);
  const OutlineResult r = ExtractOutlines(dup, std::vector<std::uint32_t>(300, 1), {plane});
  for (const PlanarPolygon& p : r.AllPolygons()) EXPECT_TRUE(IsValid(p.polygon));
  EXPECT_THROW(ExtractOutlines(dup, std::vector<std::uint32_t>(3, 1), {plane}), std::invalid_argument);
  EXPECT_THROW(ExtractOutlines(dup, std::vector<std::uint32_t>(300, 2), {plane}), std::invalid_argument);
  OutlineConfig bad;
  bad.grid_cell_factor = 0.5;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

}  // namespace
}  // namespace facet::polygon
