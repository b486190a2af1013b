#pragma once
// Simulated 2D laser scans with known poses for the scan matching tests.
#include <vector>

#include "facet/core/laser_scan.hpp"

namespace facet::scanmatch::test {

/// `frames` scans of the simulator's room (or corridor) scene along its path, true poses in
/// robot_pose; range noise on unless noiseless.
std::vector<LaserScan2D> SimulatedScans(bool corridor, std::size_t frames, bool noiseless = false,
                                        unsigned beams = 181);

}  // namespace facet::scanmatch::test
