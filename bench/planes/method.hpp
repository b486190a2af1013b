#pragma once
// One plane-extraction method of the planes benchmark: Facet's or a peer's, behind one signature.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "frames.hpp"

namespace facet::bench {

/// What one run of a method gives: a label per cloud point (0 = no plane) and the time of the
/// extraction alone [ms] (conversions into the peer's types excluded, its normals included).
struct MethodRun {
  std::vector<std::uint32_t> labels;
  double time_ms = 0.0;
  bool ran = true;  ///< false: the method has no result for this frame (left out of the table)
};

struct Method {
  std::string name;         ///< e.g. "facet grow", "pcl omps+normals"
  bool organized_only = false;
  /// Slow methods run on fewer rounds and skip the largest frames.
  bool slow = false;
  std::function<MethodRun(const BenchFrame&)> run;
};

/// Facet's own methods (always available).
std::vector<Method> FacetMethods();
/// Peers compiled in (PCL, Open3D, OpenCV when found at configure time); empty otherwise.
std::vector<Method> PclMethods();
std::vector<Method> Open3dMethods();
std::vector<Method> OpencvMethods();

}  // namespace facet::bench
