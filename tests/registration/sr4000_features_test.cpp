// Real SR4000 frames (sr4000-tof-frames: positions Y1..Y3 of a camera translated between groups,
// four frames ~31 ms apart at each, no ground truth). Within one position the camera stood still,
// so feature odometry between its frames must be near the identity; between positions the three
// estimates must chain consistently (Y1→Y3 ≈ Y1→Y2 · Y2→Y3). Prints every detector's numbers
// for docs/registration.md.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "facet/io/text_formats.hpp"
#include "facet/registration/features.hpp"
#include "support/test_data.hpp"

namespace facet::registration {
namespace {

constexpr const char* kSr4000Dir = "sr4000-tof-frames/VRO/Translation";

PointCloud Frame(const std::filesystem::path& dir, int position, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "Y%d/frm_%04d.dat", position, frame);
  return io::ReadSr4000(dir / name);
}

double Degrees(double rad) { return rad * 180.0 / M_PI; }

FeatureResult Timed(const PointCloud& s, const PointCloud& t, const FeatureOdometryConfig& c, double& ms) {
  const auto start = std::chrono::steady_clock::now();
  FeatureResult r = AlignFeatures(s, t, {}, c);
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return r;
}

TEST(Sr4000Features, StaticFramesRegisterToTheIdentity) {
  FACET_REQUIRE_SHARED(dir, kSr4000Dir);
  std::vector<std::vector<PointCloud>> frames(3);
  for (int y = 1; y <= 3; ++y)
    for (int f = 1; f <= 4; ++f) frames[static_cast<std::size_t>(y - 1)].push_back(Frame(dir, y, f));
  for (const FeatureDetector d : {FeatureDetector::kSift, FeatureDetector::kOrb, FeatureDetector::kAkaze}) {
    FeatureOdometryConfig config;
    config.detector = d;
    std::size_t converged = 0, pairs = 0, inliers = 0, matches = 0;
    double worst_m = 0.0, worst_deg = 0.0, ms_sum = 0.0;
    for (const auto& group : frames)
      for (std::size_t f = 1; f < group.size(); ++f) {
        double ms = 0.0;
        const FeatureResult r = Timed(group[f], group[0], config, ms);
        ++pairs;
        ms_sum += ms;
        matches += r.matches_3d;
        if (!r.converged) continue;
        ++converged;
        inliers += r.inliers;
        worst_m = std::max(worst_m, r.T_target_source.translation.norm());
        worst_deg = std::max(worst_deg, Degrees(RotationAngleBetween(r.T_target_source, Pose3())));
      }
    std::printf("[ sr4000 ] %-5s static: %zu/%zu converged, mean %.0f 3d matches, mean %.0f inliers, worst %.2f mm "
                "%.3f deg, %.1f ms/pair\n",
                ToString(d).c_str(), converged, pairs, static_cast<double>(matches) / static_cast<double>(pairs),
                converged ? static_cast<double>(inliers) / static_cast<double>(converged) : 0.0, 1e3 * worst_m,
                worst_deg, ms_sum / static_cast<double>(pairs));
    // The default must register every static pair. These frames differ by a median 5 cm per
    // pixel between two frames of the still camera (75 %: 14 cm); 200+ inliers average that to
    // centimetres, not millimetres (measured: 0.8–3.3 cm, 0.09–0.48°; see docs/registration.md).
    if (d == FeatureOdometryConfig{}.detector) {
      EXPECT_EQ(converged, pairs);
      EXPECT_LT(worst_m, 0.05);
      EXPECT_LT(worst_deg, 1.0);
    }
  }
}

TEST(Sr4000Features, IcpRefinementOfStaticFramesReachesMillimetres) {
  FACET_REQUIRE_SHARED(dir, kSr4000Dir);
  FeatureOdometryConfig config;
  config.refine_icp = true;
  for (int y = 1; y <= 3; ++y) {
    const PointCloud first = Frame(dir, y, 1);
    for (int f = 2; f <= 4; ++f) {
      char label[32];
      std::snprintf(label, sizeof label, "Y%d frame %d", y, f);
      SCOPED_TRACE(label);
      const FeatureResult r = AlignFeatures(Frame(dir, y, f), first, {}, config);
      ASSERT_TRUE(r.converged) << r.reason;
      EXPECT_TRUE(r.refined) << r.reason;
      EXPECT_LT(r.T_target_source.translation.norm(), 0.005);
      EXPECT_LT(Degrees(RotationAngleBetween(r.T_target_source, Pose3())), 0.15);
    }
  }
}

TEST(Sr4000Features, PositionsChainConsistently) {
  FACET_REQUIRE_SHARED(dir, kSr4000Dir);
  const PointCloud y1 = Frame(dir, 1, 1), y2 = Frame(dir, 2, 1), y3 = Frame(dir, 3, 1);
  for (const FeatureDetector d : {FeatureDetector::kSift, FeatureDetector::kOrb, FeatureDetector::kAkaze}) {
    FeatureOdometryConfig config;
    config.detector = d;
    double ms = 0.0;
    const FeatureResult r12 = Timed(y2, y1, config, ms), r23 = Timed(y3, y2, config, ms), r13 = Timed(y3, y1, config, ms);
    for (const auto* r : {&r12, &r23, &r13}) {
      const Eigen::Vector3d& t = r->T_target_source.translation;
      std::printf("[ sr4000 ] %-5s %s: %s, %zu/%zu inliers, t = (%.3f %.3f %.3f) m, %.2f deg, sigma %.1f mm\n",
                  ToString(d).c_str(), r == &r12 ? "Y2->Y1" : r == &r23 ? "Y3->Y2" : "Y3->Y1", ToString(r->status).c_str(),
                  r->inliers, r->matches_3d, t.x(), t.y(), t.z(), Degrees(RotationAngleBetween(r->T_target_source, Pose3())),
                  1e3 * std::sqrt(r->covariance.topLeftCorner<3, 3>().trace()));
    }
    if (!(r12.converged && r23.converged && r13.converged)) {
      EXPECT_NE(d, FeatureOdometryConfig{}.detector) << "the default detector must register the positions";
      continue;
    }
    const Pose3 chained = r12.T_target_source * r23.T_target_source;
    std::printf("[ sr4000 ] %-5s loop Y1->Y2->Y3 vs Y1->Y3: %.2f mm, %.3f deg\n", ToString(d).c_str(),
                1e3 * TranslationDistanceBetween(chained, r13.T_target_source),
                Degrees(RotationAngleBetween(chained, r13.T_target_source)));
    if (d != FeatureOdometryConfig{}.detector) continue;  // the others are compared, not required
    EXPECT_LT(TranslationDistanceBetween(chained, r13.T_target_source), 0.03);
    EXPECT_LT(Degrees(RotationAngleBetween(chained, r13.T_target_source)), 1.5);
  }
}

}  // namespace
}  // namespace facet::registration
