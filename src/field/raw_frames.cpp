// Folders of raw ToF frames: four 16-bit PNG phase images per frame.
#include "facet/field/raw_frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/depth_image.hpp"
#include "facet/sensor/sensors.hpp"

namespace facet::field {
namespace {
constexpr std::uint64_t kMaxPhaseImageBytes = 64ull << 20;  // a 16-bit PNG of 4096×4096 is 32 MiB raw

std::string FrameStem(std::size_t frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%06zu", frame);
  return name;
}
}  // namespace

std::filesystem::path RawPhasePath(const std::filesystem::path& dir, std::size_t frame, int k) {
  return dir / (FrameStem(frame) + "_m" + std::to_string(k) + ".png");
}

std::filesystem::path FramePcdPath(const std::filesystem::path& dir, std::size_t frame) {
  return dir / (FrameStem(frame) + ".pcd");
}

void WriteRawFrame(const std::filesystem::path& dir, std::size_t frame, const sensor::TofPhaseImages& raw) {
  for (int k = 0; k < 4; ++k) {
    io::Raster16 r;
    r.width = raw.width;
    r.height = raw.height;
    r.pixels.resize(raw.m[k].size());
    std::transform(raw.m[k].begin(), raw.m[k].end(), r.pixels.begin(), [](float m) {
      return static_cast<std::uint16_t>(std::isnan(m) ? 0.0f : std::clamp(std::round(m), 0.0f, 65535.0f));
    });
    io::WriteFileAtomically(RawPhasePath(dir, frame, k + 1), io::EncodePng16(r));
  }
}

std::vector<std::size_t> ListRawFrames(const std::filesystem::path& dir) {
  std::vector<std::size_t> frames;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    // frame_NNNNNN_m1.png: 6 digits exactly.
    if (name.size() != 19 || !name.starts_with("frame_") || !name.ends_with("_m1.png")) continue;
    const std::string digits = name.substr(6, 6);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    frames.push_back(static_cast<std::size_t>(std::stoul(digits)));
  }
  std::sort(frames.begin(), frames.end());
  for (std::size_t f : frames)
    for (int k = 2; k <= 4; ++k)
      if (!std::filesystem::is_regular_file(RawPhasePath(dir, f, k), ec))
        throw FormatError::InFile(RawPhasePath(dir, f, k).string(),
                                  "missing: frame " + std::to_string(f) + " has m1 but not m" + std::to_string(k));
  return frames;
}

sensor::TofPhaseImages ReadRawFrame(const std::filesystem::path& dir, std::size_t frame,
                                    double modulation_frequency_hz) {
  sensor::TofPhaseImages raw;
  raw.modulation_frequency_hz = modulation_frequency_hz;
  for (int k = 0; k < 4; ++k) {
    const std::filesystem::path path = RawPhasePath(dir, frame, k + 1);
    const io::Raster16 r = io::DecodeDepthRaster(io::ReadWholeFile(path, kMaxPhaseImageBytes), path.string());
    if (k == 0) {
      raw.width = r.width;
      raw.height = r.height;
    }
    raw.m[k].assign(r.pixels.begin(), r.pixels.end());
  }
  return raw;
}

std::optional<CameraIntrinsics> TofCameraForSize(std::uint32_t width, std::uint32_t height) {
  for (const auto& camera : {sensor::CamCube2Camera(), sensor::Sr3000Camera()}) {
    const CameraIntrinsics k = sensor::IntrinsicsOf(camera);
    if (k.width == width && k.height == height) return k;
  }
  return std::nullopt;
}

}  // namespace facet::field
