// Peers not found at configure time contribute no method.
#include "method.hpp"

namespace facet::bench {
#ifndef FACET_BENCH_WITH_PCL
std::vector<Method> PclMethods() { return {}; }
#endif
#ifndef FACET_BENCH_WITH_OPEN3D
std::vector<Method> Open3dMethods() { return {}; }
#endif
#ifndef FACET_BENCH_WITH_OPENCV
std::vector<Method> OpencvMethods() { return {}; }
#endif
}  // namespace facet::bench
