// facet tof decode: four 16-bit phase images (PNG or TIFF) → intensity, amplitude, phase and
// distance (seed 004 eq. 1–4) → an organized PCD; eight images at two frequencies are unwrapped.
#include <chrono>

#include "cli_common.hpp"
#include "facet/core/error.hpp"
#include "facet/field/raw_frames.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/depth_image.hpp"
#include "facet/io/pcd.hpp"
#include "facet/sensor/tof.hpp"

namespace facet::cli {
namespace {

struct TofOptions {
  std::vector<std::string> raw;
  std::vector<double> frequencies_hz;
  std::string output;
  bool json = false;
};

constexpr double kDefaultFrequencyHz = 20e6;

// The camera by image size: the presets of the simulator (PCD keeps no intrinsics).
CameraIntrinsics CameraForSize(std::uint32_t width, std::uint32_t height) {
  if (const auto camera = field::TofCameraForSize(width, height)) return *camera;
  throw UsageError("tof decode: no camera preset for " + std::to_string(width) + "x" +
                   std::to_string(height) + " phase images (known: 204x204 CamCube 2.0, 176x144 SR-3000)");
}

sensor::TofPhaseImages ReadPhases(const std::vector<std::string>& files, std::size_t first,
                                  double frequency_hz) {
  sensor::TofPhaseImages raw;
  raw.modulation_frequency_hz = frequency_hz;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::string& file = files[first + k];
    RequireInputFile(file);
    const io::Raster16 r = io::DecodeDepthRaster(io::ReadWholeFile(file, 1ull << 30), file);
    if (k == 0) {
      raw.width = r.width;
      raw.height = r.height;
    } else if (r.width != raw.width || r.height != raw.height) {
      throw UsageError(file + ": phase image of " + std::to_string(r.width) + "x" + std::to_string(r.height) +
                       ", but " + files[first] + " is " + std::to_string(raw.width) + "x" +
                       std::to_string(raw.height));
    }
    raw.m[k].assign(r.pixels.begin(), r.pixels.end());
  }
  return raw;
}

nlohmann::json Describe(const sensor::TofDecodeResult& d, double frequency_hz) {
  return {{"frequency_hz", frequency_hz},
          {"wavelength_m", d.wavelength_m},
          {"ambiguity_m", d.ambiguity_m},
          {"valid", d.valid},
          {"saturated", d.saturated},
          {"low_amplitude", d.low_amplitude},
          {"status", sensor::ToString(d.status)}};
}

CommandOutput RunTofDecode(const TofOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> f = o.frequencies_hz;
  if (f.empty()) f.push_back(kDefaultFrequencyHz);
  if (o.raw.size() != 4 * f.size())
    throw UsageError("tof decode: " + std::to_string(o.raw.size()) + " phase images for " +
                     std::to_string(f.size()) +
                     " frequency(ies): give 4 per frequency (m1 m2 m3 m4), 1 or 2 frequencies");
  if (f.size() > 2) throw UsageError("tof decode: at most two --frequency values");
  for (double hz : f)
    if (!(hz >= 1e5 && hz <= 1e9))
      throw UsageError("tof decode: --frequency " + Number(hz) + " is out of range 1e5..1e9 Hz");
  std::vector<sensor::TofDecodeResult> decoded;
  for (std::size_t i = 0; i < f.size(); ++i)
    decoded.push_back(sensor::DecodeTof(ReadPhases(o.raw, 4 * i, f[i])));
  if (decoded.size() == 2 && (decoded[0].width != decoded[1].width || decoded[0].height != decoded[1].height))
    throw UsageError("tof decode: the two frequencies' phase images differ in size");
  const CameraIntrinsics camera = CameraForSize(decoded[0].width, decoded[0].height);
  CommandOutput out;
  out.json["frequencies"] = nlohmann::json::array();
  for (std::size_t i = 0; i < f.size(); ++i) out.json["frequencies"].push_back(Describe(decoded[i], f[i]));
  std::vector<float> distance = decoded[0].distance_m;
  double range_m = decoded[0].ambiguity_m;
  if (decoded.size() == 2) {
    const sensor::TofUnwrapResult u = sensor::UnwrapTwoFrequencies(decoded[0], decoded[1]);
    distance = u.distance_m;
    range_m = u.unambiguous_range_m;
    out.json["inconsistent"] = u.inconsistent;
  }
  PointCloud cloud = sensor::TofToCloud(distance, decoded[0].amplitude, camera);
  io::WritePcd(o.output, cloud, io::PcdEncoding::kBinaryCompressed);
  const std::size_t valid = cloud.CountValid();
  out.json["width"] = camera.width;
  out.json["height"] = camera.height;
  out.json["valid"] = valid;
  out.json["ambiguity_m"] = decoded[0].ambiguity_m;
  out.json["unambiguous_range_m"] = range_m;
  out.json["output"] = o.output;
  out.json["time_ms"] = MillisecondsSince(start);
  out.summary = "decoded " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                " ToF frame: " + std::to_string(valid) + " valid pixels, unambiguous range " +
                Number(range_m) + " m -> " + o.output;
  return out;
}

}  // namespace

void RegisterTof(CLI::App& app, Action& action) {
  CLI::App* tof = app.add_subcommand("tof", "time-of-flight raw data (seed 004 eq. 1-4)");
  tof->require_subcommand(1);
  CLI::App* sub =
      tof->add_subcommand("decode", "four phase images -> intensity, amplitude, phase, distance -> PCD");
  auto o = std::make_shared<TofOptions>();
  sub->add_option("RAW", o->raw, "16-bit PNG/TIFF phase images m1 m2 m3 m4 (8 for two frequencies)")
      ->required();
  sub->add_option(
         "--frequency", o->frequencies_hz,
         "modulation frequency [Hz] (default " + Number(kDefaultFrequencyHz) + "); give twice to unwrap")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("-o,--output", o->output, "output PCD (organized, intensity = amplitude)")->required();
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() -> CommandOutput { return RunTofDecode(*o); }; });
}

}  // namespace facet::cli
