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

namespace facet::scanmatch::test {

/// A ring corridor, 2 m wide, around a 10 m × 6 m block (outer walls 14 m × 10 m), with a few
/// boxes and pillars along the walls; the laser (at 0.5 m) drives `loops` times round the
/// centre line (rounded corners), 0.1 m per scan, from the middle of the bottom side. Range
/// noise on; true poses in robot_pose, time stamps 0.1 s apart.
std::vector<LaserScan2D> LoopCorridorScans(double loops);

/// Two parallel featureless walls 2 m apart along x (no ends within the laser's range): the
/// laser drives `length_m` along +x and back (turning on the spot at the end).
std::vector<LaserScan2D> FeaturelessCorridorScans(double length_m);

}  // namespace facet::scanmatch::test
