#pragma once
/// \file A folder of raw ToF frames, as `facet simulate --raw` writes it and `facet field` reads it:
/// per frame N (six digits) the four phase images frame_NNNNNN_m1.png … frame_NNNNNN_m4.png,
/// 16-bit single-channel PNG, m_k = B + A·cos(φ + (k − 1)·π/2) in counts (seed 004 eq. 1–4),
/// and poses.txt beside them (one TUM line per frame). The simulator also writes the decoded
/// frame_NNNNNN.pcd, whose "class" field is the ground truth; the raw path reads it for the truth
/// only. The modulation frequency is not stored in the images (it is a camera setting).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include "facet/core/intrinsics.hpp"
#include "facet/sensor/tof.hpp"

namespace facet::field {

/// dir / "frame_NNNNNN_mK.png", k = 1..4.
std::filesystem::path RawPhasePath(const std::filesystem::path& dir, std::size_t frame, int k);
/// dir / "frame_NNNNNN.pcd".
std::filesystem::path FramePcdPath(const std::filesystem::path& dir, std::size_t frame);

/// Writes the four phase images of `raw` (samples rounded and clipped to 0..65535), atomically.
void WriteRawFrame(const std::filesystem::path& dir, std::size_t frame, const sensor::TofPhaseImages& raw);

/// The frame numbers N with a frame_NNNNNN_m1.png in `dir`, sorted. FormatError naming the file
/// when one of the frame's other three images is missing.
std::vector<std::size_t> ListRawFrames(const std::filesystem::path& dir);

/// Reads the four images of `frame`. Images of different sizes are read as they are (the decoder
/// reports kSizeMismatch, the pipeline stops for that frame); FormatError for a corrupt file.
sensor::TofPhaseImages ReadRawFrame(const std::filesystem::path& dir, std::size_t frame,
                                    double modulation_frequency_hz);

/// The ToF camera preset of the simulator for an image size (204×204 CamCube 2.0, 176×144
/// SR-3000): raw images carry no intrinsics. nullopt for another size.
std::optional<CameraIntrinsics> TofCameraForSize(std::uint32_t width, std::uint32_t height);

}  // namespace facet::field
