// Real ToF data: four static SR4000 frames per camera position (../shared/data/sr4000-tof-frames).
// The median and amplitude filters must lower the temporal noise of the range measured per pixel
// across the frames of one position. Prints the numbers reported in docs/field.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "facet/field/map_output.hpp"
#include "facet/filter/range_filters.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/text_formats.hpp"
#include "support/test_data.hpp"

namespace facet::filter {
namespace {

// Per-pixel temporal σ of the range over the frames, for the pixels valid in every frame of
// both `a` and `b` (so a filter is judged on the same pixels as the raw data).
struct TemporalNoise {
  double median_std_m = 0;  ///< median over the pixels: the typical pixel
  double mean_std_m = 0;    ///< mean over the pixels: dominated by the worst pixels
  std::size_t pixels = 0;
};

// Per-pixel σ image (NaN where a frame is invalid), for the pictures of docs/field.md.
std::vector<float> SigmaImage(const std::vector<PointCloud>& frames) {
  std::vector<float> sigma(frames[0].size(), NAN);
  for (std::size_t i = 0; i < sigma.size(); ++i) {
    double s = 0, s2 = 0;
    bool all = true;
    for (const PointCloud& f : frames) {
      if (!(all = all && f.IsValid(i))) break;
      const double r = f.points[i].norm();
      s += r, s2 += r * r;
    }
    const double n = static_cast<double>(frames.size());
    if (all) sigma[i] = static_cast<float>(std::sqrt(std::max(0.0, (s2 - s * s / n) / (n - 1))));
  }
  return sigma;
}

TemporalNoise Measure(const std::vector<PointCloud>& frames, const std::vector<PointCloud>& other) {
  std::vector<double> stds;
  for (std::size_t i = 0; i < frames[0].size(); ++i) {
    double s = 0, s2 = 0;
    bool all = true;
    for (std::size_t k = 0; k < frames.size() && all; ++k) all = frames[k].IsValid(i) && other[k].IsValid(i);
    if (!all) continue;
    for (const PointCloud& f : frames) {
      const double r = f.points[i].norm();
      s += r;
      s2 += r * r;
    }
    const double n = static_cast<double>(frames.size());
    stds.push_back(std::sqrt(std::max(0.0, (s2 - s * s / n) / (n - 1))));
  }
  TemporalNoise t;
  t.pixels = stds.size();
  if (stds.empty()) return t;
  double sum = 0;
  for (double v : stds) sum += v;
  t.mean_std_m = sum / static_cast<double>(stds.size());
  std::nth_element(stds.begin(), stds.begin() + static_cast<std::ptrdiff_t>(stds.size() / 2), stds.end());
  t.median_std_m = stds[stds.size() / 2];
  return t;
}

TEST(Sr4000TemporalNoise, MedianAndAmplitudeFiltersReduceIt) {
  FACET_REQUIRE_SHARED(root, "sr4000-tof-frames/VRO/Translation");
  std::size_t positions = 0;
  for (const char* position : {"Y1", "Y2", "Y3", "Y4"}) {
    std::vector<PointCloud> raw;
    for (int k = 1; k <= 4; ++k) {
      const auto file = root / position / ("frm_000" + std::to_string(k) + ".dat");
      if (std::filesystem::exists(file)) raw.push_back(io::ReadSr4000(file));
    }
    if (raw.size() < 2) continue;  // held back or absent
    ++positions;
    std::printf("%s (%zu frames), temporal range sigma, median / mean over the pixels kept [mm]:\n", position,
                raw.size());
    // A window filter changes pixels: judged on the pixels it keeps, against the raw values of
    // the same pixels. The amplitude filter only removes pixels: judged on what it keeps against
    // every raw pixel (the pixels it drops must be the noisy ones).
    auto check = [&](const char* name, bool removes_only, auto&& apply) {
      std::vector<PointCloud> out = raw;
      for (PointCloud& f : out) apply(f);
      const TemporalNoise all = Measure(raw, raw), after = Measure(out, raw);
      const TemporalNoise before = removes_only ? all : Measure(raw, out);
      std::printf("  %-18s raw %6.2f / %6.2f -> %6.2f / %6.2f on %zu of %zu px\n", name,
                  1e3 * before.median_std_m, 1e3 * before.mean_std_m, 1e3 * after.median_std_m,
                  1e3 * after.mean_std_m, after.pixels, all.pixels);
      EXPECT_LT(after.median_std_m, before.median_std_m) << position << " " << name;
      EXPECT_LT(after.mean_std_m, before.mean_std_m) << position << " " << name;
      EXPECT_GT(after.pixels, all.pixels / 2) << position << " " << name;
    };
    MedianFilterConfig m5;
    m5.window = 5;
    check("amplitude", true, [](PointCloud& f) { FilterAmplitude(f); });
    check("median 3x3", false, [](PointCloud& f) { FilterMedian(f); });
    check("median 5x5", false, [&](PointCloud& f) { FilterMedian(f, m5); });
    check("amplitude+median3", true, [](PointCloud& f) {
      FilterAmplitude(f);
      FilterMedian(f);
    });
    // FACET_FIELD_PICTURES=DIR: σ images (0 .. 5 cm, rows flipped so the image is upright).
    if (const char* dir = std::getenv("FACET_FIELD_PICTURES");
        dir != nullptr && position == std::string("Y1")) {
      std::vector<PointCloud> both = raw;
      for (PointCloud& f : both) FilterAmplitude(f), FilterMedian(f);
      for (const auto& [name, frames] : {std::pair{"raw", &raw}, std::pair{"filtered", &both}}) {
        const std::vector<float> sigma = SigmaImage(*frames);
        std::vector<float> flipped(sigma.size());
        const std::uint32_t w = raw[0].width, h = raw[0].height;
        for (std::uint32_t v = 0; v < h; ++v)
          std::copy_n(sigma.begin() + std::ptrdiff_t{v} * w, w,
                      flipped.begin() + std::ptrdiff_t{h - 1 - v} * w);
        io::WriteFileAtomically(std::filesystem::path(dir) / (std::string("sr4000_sigma_") + name + ".png"),
                                io::EncodePngRgb(field::HeatMap(flipped, w, h, 0.05, 2)));
      }
    }
  }
  if (positions == 0) GTEST_SKIP() << "no SR4000 position with two frames or more";
}

}  // namespace
}  // namespace facet::filter
