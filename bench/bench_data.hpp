#pragma once
// Files the benchmarks read: real frames from ../shared/data when present, else generated ones.
#include <string>

namespace facet::bench {

/// A 640×480 binary_compressed PCD frame: a real mOSD Kinect frame if the shared data is there,
/// else a simulated Kinect frame written to a temporary file. Created once per process.
const std::string& KinectFramePcd();

}  // namespace facet::bench
