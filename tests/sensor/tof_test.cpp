// ToF decoding (seed 004 eq. 1–4) against hand-made samples and the simulator's raw frames,
// two-frequency unwrapping, and the bad-input statuses.
#include "facet/sensor/tof.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "facet/sensor/sensors.hpp"

namespace facet::sensor {
namespace {

// A W×H range image whose pixel i sits at range `range(i)` along the camera ray, amplitude 5000.
PointCloud RangeImage(std::uint32_t w, std::uint32_t h, double (*range)(std::size_t)) {
  const CameraIntrinsics k = IntrinsicsOf(CamCube2Camera());
  PointCloud c = PointCloud::Organized(w, h);
  c.intensity.assign(c.size(), 5000.0f);
  for (std::size_t i = 0; i < c.size(); ++i)
    c.points[i] =
        k.BackProjectRange(static_cast<double>(i % w), static_cast<double>(i / w), range(i)).cast<float>();
  return c;
}

TofPhaseImages OnePixel(float m1, float m2, float m3, float m4) {
  TofPhaseImages raw;
  raw.width = raw.height = 1;
  raw.m = {{{m1}, {m2}, {m3}, {m4}}};
  return raw;
}

TEST(TofDecode, EquationsOnHandMadeSamplesInEveryQuadrant) {
  const double ambiguity = kSpeedOfLight_m_per_s / 20e6 / 2;
  EXPECT_NEAR(ambiguity, 7.4948, 1e-3);
  for (double phi : {0.3, 1.9, 3.5, 5.9}) {  // one angle per quadrant
    const double B = 1000, A = 400;
    std::array<float, 4> m{};
    for (int k = 0; k < 4; ++k) m[k] = static_cast<float>(B + A * std::cos(phi + k * std::numbers::pi / 2));
    const TofDecodeResult r = DecodeTof(OnePixel(m[0], m[1], m[2], m[3]));
    ASSERT_EQ(r.status, TofStatus::kOk);
    EXPECT_NEAR(r.intensity[0], B, 1e-3);
    EXPECT_NEAR(r.amplitude[0], A, 1e-2);
    EXPECT_NEAR(r.phase_rad[0], phi, 1e-5);
    EXPECT_NEAR(r.distance_m[0], ambiguity * phi / (2 * std::numbers::pi), 1e-5);
    EXPECT_NEAR(r.ambiguity_m, ambiguity, 1e-9);
  }
}

TEST(TofDecode, SimulatedRawFramesDecodeToTheirRangesModuloTheAmbiguity) {
  auto range = [](std::size_t i) { return 0.4 + 0.001 * static_cast<double>(i); };  // 0.4 .. 10.6 m
  const PointCloud image = RangeImage(204, 50, range);
  for (double f : {20e6, 30e6}) {
    TofRawConfig config;
    config.modulation_frequency_hz = f;
    config.amplitude_gain = 1.0;
    const TofDecodeResult r = DecodeTof(SimulateTofRaw(image, config, 1));
    ASSERT_EQ(r.status, TofStatus::kOk);
    EXPECT_EQ(r.valid, image.size());
    for (std::size_t i = 0; i < image.size(); i += 97) {
      const double wrapped = std::fmod(range(i), r.ambiguity_m);
      double error = std::abs(r.distance_m[i] - wrapped);
      error = std::min(error, r.ambiguity_m - error);  // 0 and λ/2 are the same phase
      // 16-bit rounding of the samples: phase error ~ 0.5 / A rad → ~0.5 mm at A = 5000.
      EXPECT_LT(error, 2e-3) << "pixel " << i << " at " << f << " Hz";
      EXPECT_NEAR(r.amplitude[i], 5000, 2);
    }
  }
}

TEST(TofUnwrap, TwoFrequenciesRecoverRangesBeyondBothAmbiguities) {
  auto range = [](std::size_t i) { return 0.5 + 0.0013 * static_cast<double>(i); };  // 0.5 .. 13.8 m
  const PointCloud image = RangeImage(204, 50, range);
  TofRawConfig a, b;
  a.modulation_frequency_hz = 20e6;  // 7.49 m
  b.modulation_frequency_hz = 16e6;  // 9.37 m; together 37.5 m (gcd 4 MHz)
  a.sample_noise_counts = b.sample_noise_counts = 3.0;
  a.amplitude_gain = b.amplitude_gain = 1.0;
  const TofUnwrapResult u =
      UnwrapTwoFrequencies(DecodeTof(SimulateTofRaw(image, a, 1)), DecodeTof(SimulateTofRaw(image, b, 2)));
  ASSERT_EQ(u.status, TofStatus::kOk);
  EXPECT_NEAR(u.unambiguous_range_m, kSpeedOfLight_m_per_s / (2 * 4e6), 1e-6);
  EXPECT_EQ(u.valid, image.size());
  double worst = 0;
  for (std::size_t i = 0; i < image.size(); ++i)
    worst = std::max(worst, std::abs(u.distance_m[i] - range(i)));
  EXPECT_LT(worst, 0.02);
}

TEST(TofDecode, BadInputIsAStatusNeverACrash) {
  TofPhaseImages raw = OnePixel(1, 2, 3, 4);
  raw.m[2].push_back(5);  // one image larger than the others
  EXPECT_EQ(DecodeTof(raw).status, TofStatus::kSizeMismatch);
  TofPhaseImages empty;
  EXPECT_EQ(DecodeTof(empty).status, TofStatus::kEmpty);
  const TofDecodeResult saturated = DecodeTof(OnePixel(65535, 100, 200, 300));
  EXPECT_EQ(saturated.status, TofStatus::kNoValidPixel);
  EXPECT_EQ(saturated.saturated, 1u);
  EXPECT_TRUE(std::isnan(saturated.distance_m[0]));
  const TofDecodeResult flat = DecodeTof(OnePixel(500, 500, 500, 500));  // zero amplitude: no phase
  EXPECT_EQ(flat.low_amplitude, 1u);
  EXPECT_TRUE(std::isnan(flat.distance_m[0]));
  const TofDecodeResult nan = DecodeTof(OnePixel(NAN, 1, 2, 3));
  EXPECT_EQ(nan.valid, 0u);
  raw = OnePixel(1, 2, 3, 4);
  raw.modulation_frequency_hz = 0;
  EXPECT_THROW(DecodeTof(raw), std::invalid_argument);
  TofDecodeConfig bad;
  bad.min_amplitude = -1;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
  // Equal frequencies carry no unwrapping information; different sizes are a mismatch.
  const TofDecodeResult one = DecodeTof(OnePixel(900, 500, 100, 500));
  EXPECT_EQ(UnwrapTwoFrequencies(one, one).status, TofStatus::kNoValidPixel);
  EXPECT_EQ(UnwrapTwoFrequencies(one, DecodeTof(empty)).status, TofStatus::kSizeMismatch);
  EXPECT_THROW(TofToCloud({1.0f}, {}, IntrinsicsOf(CamCube2Camera())), std::invalid_argument);
  EXPECT_THROW(SimulateTofRaw(PointCloud::Unorganized(3), TofRawConfig{}, 1), std::invalid_argument);
}

TEST(TofDecode, BackProjectionPutsEachDistanceOnItsRay) {
  const CameraIntrinsics k = IntrinsicsOf(Sr3000Camera());
  std::vector<float> d(std::size_t{k.width} * k.height, 2.0f);
  d[5] = NAN;
  const PointCloud c = TofToCloud(d, {}, k);
  EXPECT_EQ(c.CountValid(), d.size() - 1);
  EXPECT_NEAR(c.points[1000].norm(), 2.0f, 1e-5);
  EXPECT_GT(c.points[1000].z(), 0.0f);
}

}  // namespace
}  // namespace facet::sensor
