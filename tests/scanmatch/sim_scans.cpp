#include "sim_scans.hpp"

#include "facet/sensor/ray_caster.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/sensors.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::scanmatch::test {

std::vector<LaserScan2D> SimulatedScans(bool corridor, std::size_t frames, bool noiseless, unsigned beams) {
  std::vector<Pose3> path;
  sensor::Scene scene;
  if (corridor) {
    const sensor::CorridorConfig c;
    scene = sensor::MakeCorridor(c);
    path = sensor::CorridorPath(c, frames);
  } else {
    const sensor::RoomConfig c;
    scene = sensor::MakeRoom(c);
    path = sensor::RoomPath(c, frames);
  }
  const sensor::RayCaster caster(std::move(scene));
  sensor::Laser2DConfig laser;
  laser.beams = beams;
  if (noiseless) laser.noise = sensor::Noiseless();
  std::vector<LaserScan2D> scans;
  for (std::size_t i = 0; i < path.size(); ++i) {
    sensor::Laser2DFrame f = sensor::SimulateLaser2D(caster, laser, path[i], 1000 + i);
    f.scan.timestamp_s = 0.1 * double(i);
    scans.push_back(std::move(f.scan));
  }
  return scans;
}

}  // namespace facet::scanmatch::test
