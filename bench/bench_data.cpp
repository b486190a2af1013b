#include "bench_data.hpp"

#include <filesystem>

#include "facet/io/pcd.hpp"
#include "facet/sensor/ray_caster.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/sensors.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::bench {

const std::string& KinectFramePcd() {
  static const std::string path = [] {
    const std::filesystem::path real = std::filesystem::path(FACET_SHARED_DATA_DIR) /
                                       "pcl-mOSD-kinect-objects/segmentation/mOSD/test/test5.pcd";
    if (std::filesystem::exists(real)) return real.string();
    // No shared data: a simulated Kinect frame of the room instead.
    const sensor::RoomConfig room;
    const sensor::RayCaster caster(sensor::MakeRoom(room));
    const PointCloud cloud =
        sensor::SimulateRangeCamera(caster, sensor::KinectCamera(), sensor::RoomPath(room, 1).front(), 1);
    const auto tmp = std::filesystem::temp_directory_path() / "facet-bench-kinect.pcd";
    io::WritePcd(tmp, cloud, io::PcdEncoding::kBinaryCompressed);
    return tmp.string();
  }();
  return path;
}

}  // namespace facet::bench
