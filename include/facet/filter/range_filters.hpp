#pragma once
/// \file Range-image filters of seed 004 §3.4 on organized ToF clouds (points in the sensor frame,
/// cloud.intensity = amplitude). Each filter invalidates pixels in place (sets them to NaN) and
/// reports how many it removed; pixels are never moved except by the median filter, which slides
/// a point along its own ray to the median range of its window.
///
/// Data-dependent problems are statuses, not exceptions: an unorganized cloud cannot be filtered
/// by the window filters (kNotOrganized, cloud unchanged), a cloud without amplitude cannot be
/// amplitude-filtered (kNoAmplitude). Bad configurations throw std::invalid_argument (Validate).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::filter {

enum class FilterStatus : std::uint8_t { kOk, kNotOrganized, kNoAmplitude, kEmpty };
const char* ToString(FilterStatus status);

struct FilterResult {
  FilterStatus status = FilterStatus::kOk;
  std::size_t removed = 0;  ///< valid pixels made invalid
  std::size_t changed = 0;  ///< valid pixels moved (median filter only)
};

/// Drops pixels of unusually low amplitude (weak return, noisy phase) or high amplitude
/// (saturation, specular or multipath light).
struct AmplitudeFilterConfig {
  double min_amplitude = 50.0;     ///< [counts], >= 0: pixels below are dropped
  double max_amplitude = 60000.0;  ///< [counts], > min_amplitude: pixels above are dropped
};
void Validate(const AmplitudeFilterConfig& config);
FilterResult FilterAmplitude(PointCloud& cloud, const AmplitudeFilterConfig& config = {});

/// Median of the radial range over a square window, taken over the pixels of the window on the
/// pixel's own surface (range within max_jump_m of it; a thin branch in front of the ground is
/// not pulled onto the ground); the pixel keeps its ray. A pixel with fewer than min_support such
/// pixels (itself included) is dropped as an isolated return. Invalid pixels stay invalid.
struct MedianFilterConfig {
  std::uint32_t window = 3;       ///< [px], 3 or 5
  double max_jump_m = 0.1;        ///< [m], > 0
  std::uint32_t min_support = 3;  ///< [px], 1..window²
};
void Validate(const MedianFilterConfig& config);
FilterResult FilterMedian(PointCloud& cloud, const MedianFilterConfig& config = {});

/// Keeps min_range_m <= range <= max_range_m (seed 004: only objects nearer than 1 m matter for
/// obstacle recognition). Works on organized and unorganized clouds.
struct RangeGateConfig {
  double min_range_m = 0.0;  ///< [m], >= 0
  double max_range_m = 1.0;  ///< [m], > min_range_m
};
void Validate(const RangeGateConfig& config);
FilterResult GateRange(PointCloud& cloud, const RangeGateConfig& config = {});

/// Mixed pixels (a pixel straddling a depth edge reads a range between foreground and
/// background): a pixel whose two opposite neighbours (left and right, or above and below) are
/// both valid and both differ from it by more than max(jump_m, jump_relative · range) is dropped,
/// and so is a pixel whose every valid 4-neighbour is that far (a lone return off the edge).
/// True edge pixels keep the neighbour on their own surface and survive.
struct DepthEdgeConfig {
  double jump_m = 0.05;         ///< [m], > 0
  double jump_relative = 0.03;  ///< [-], >= 0, fraction of the pixel's range
};
void Validate(const DepthEdgeConfig& config);
FilterResult RemoveDepthEdges(PointCloud& cloud, const DepthEdgeConfig& config = {});

/// The same filters on a range image (|p| per pixel of a cloud, NaN where invalid), so that a
/// chain of them computes the ranges once and moves the points once (RunFilterStage). The
/// per-pixel filters work in place; the window filters read `range` and write `out` (resized).
/// No validation and no status here: the cloud-level functions above check both.
std::vector<float> RangeImage(const PointCloud& cloud);
/// The same into `out` (its memory reused: a stream of frames allocates once).
void RangeImage(const PointCloud& cloud, std::vector<float>& out);
/// Moves every valid point of `cloud` along its ray from range `before` to `after`, and makes it
/// invalid where `after` is NaN (both images of the cloud's size).
void MoveToRanges(PointCloud& cloud, const std::vector<float>& before, const std::vector<float>& after);
FilterResult GateRanges(std::vector<float>& range, const RangeGateConfig& config);
FilterResult AmplitudeOfRanges(std::vector<float>& range, const std::vector<float>& amplitude,
                               const AmplitudeFilterConfig& config);
FilterResult MedianOfRanges(const std::vector<float>& range, std::uint32_t width, std::uint32_t height,
                            const MedianFilterConfig& config, std::vector<float>& out);
FilterResult DepthEdgesOfRanges(const std::vector<float>& range, std::uint32_t width, std::uint32_t height,
                                const DepthEdgeConfig& config, std::vector<float>& out);

}  // namespace facet::filter
