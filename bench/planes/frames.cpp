#include "frames.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "facet/io/depth_image.hpp"
#include "facet/io/pcd.hpp"
#include "facet/sensor/ray_caster.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/sensors.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::bench {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint32_t> SimulatorTruth(const PointCloud& cloud) {
  std::vector<std::uint32_t> t(cloud.size(), 0);
  if (const ExtraField* f = cloud.FindExtra("plane_id"))
    for (std::size_t i = 0; i < cloud.size(); ++i) t[i] = static_cast<std::uint32_t>(f->values[i]);
  return t;
}

BenchFrame Simulated(const std::string& name, const sensor::RangeCameraConfig& camera, const char* sensor_kind) {
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  BenchFrame f;
  f.name = name;
  f.sensor = sensor_kind;
  f.cloud = sensor::SimulateRangeCamera(caster, camera, sensor::CameraPose(sensor::RoomPath(room, 3)[1]), 7);
  f.truth = SimulatorTruth(f.cloud);
  f.min_truth_points = f.cloud.size() / 100;  // planes of at least 1 % of the image
  return f;
}

BenchFrame SimulatedLaser() {
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  sensor::Laser3DConfig laser;
  laser.scan.density = 2;  // 361 beams × 181 tilt rows
  BenchFrame f;
  f.name = "sim tilted laser room 361x181";
  f.sensor = "laser";
  f.cloud = sensor::SimulateLaser3D(caster, laser, sensor::RoomPath(room, 3)[1], 7);
  f.truth = SimulatorTruth(f.cloud);
  f.min_truth_points = f.cloud.size() / 100;
  return f;
}

// mOSD: labels 1..9 are the table; objects (>= 10) are not labelled face by face.
BenchFrame Mosd(const fs::path& path) {
  BenchFrame f;
  f.name = "mOSD " + path.stem().string();
  f.sensor = "kinect";
  f.cloud = io::ReadPcd(path);
  f.truth.assign(f.cloud.size(), 0);
  for (std::size_t i = 0; i < f.cloud.size() && i < f.cloud.labels.size(); ++i)
    if (f.cloud.labels[i] >= 1 && f.cloud.labels[i] <= 9) f.truth[i] = 1;
  f.cloud.labels.clear();  // no method may see the ground truth
  f.min_truth_points = 1;
  return f;
}

// The 3×3 matrix named `tag` of an OpenCV FileStorage XML (the CAPE calibration file).
std::vector<double> XmlMatrix(const fs::path& path, const std::string& tag) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const auto at = text.find("<" + tag);
  const auto data = text.find("<data>", at);
  const auto end = text.find("</data>", data);
  if (at == std::string::npos || data == std::string::npos || end == std::string::npos)
    throw std::runtime_error(path.string() + ": no matrix " + tag);
  std::istringstream values(text.substr(data + 6, end - data - 6));
  std::vector<double> m;
  for (double v; values >> v;) m.push_back(v);
  if (m.size() != 9) throw std::runtime_error(path.string() + ": " + tag + " is not 3x3");
  return m;
}

BenchFrame CapeExample(const fs::path& dir) {
  const auto k = XmlMatrix(dir / "calib_params.xml", "IR_intrinsic_params");
  io::DepthImageMeta meta;
  meta.intrinsics = {640, 480, k[0], k[4], k[2], k[5]};
  meta.depth_scale_m = 0.001;
  BenchFrame f;
  f.name = "CAPE depth_0";
  f.sensor = "kinect";
  f.cloud = io::ReadDepthImage(dir / "depth_0.png", meta);
  return f;
}

}  // namespace

std::vector<BenchFrame> LoadFrames(const std::string& shared_dir, bool real) {
  std::vector<BenchFrame> frames;
  frames.push_back(Simulated("sim SR-3000 room 176x144", sensor::Sr3000Camera(), "tof"));
  frames.push_back(Simulated("sim CamCube room 204x204", sensor::CamCube2Camera(), "tof"));
  frames.push_back(Simulated("sim Kinect room 640x480", sensor::KinectCamera(), "kinect"));
  frames.push_back(SimulatedLaser());
  if (!real) {
    for (std::size_t k = 0; k < frames.size(); ++k) frames[k].index = k;
    return frames;
  }
  const fs::path root(shared_dir);
  const fs::path mosd = root / "pcl-mOSD-kinect-objects/segmentation/mOSD/test";
  for (const char* name : {"test0.pcd", "test5.pcd", "test24.pcd", "test35.pcd", "test42.pcd"})
    if (fs::exists(mosd / name)) frames.push_back(Mosd(mosd / name));
  const fs::path grabber = root / "pcl-organized-frames/test/grabber_sequences/pcd";
  if (fs::exists(grabber)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(grabber)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (!files.empty()) {
      BenchFrame f;
      f.name = "pcl grabber " + files.front().stem().string().substr(6, 15);
      f.sensor = "kinect";
      f.cloud = io::ReadPcd(files.front());
      frames.push_back(std::move(f));
    }
  }
  const fs::path cape = root / "cape-rgbd-example-frame/Data/seq_example";
  if (fs::exists(cape / "depth_0.png")) frames.push_back(CapeExample(cape));
  for (std::size_t k = 0; k < frames.size(); ++k) frames[k].index = k;
  return frames;
}

}  // namespace facet::bench
