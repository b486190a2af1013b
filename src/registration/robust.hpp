#pragma once
/// \file Robust-fit helpers shared by the ICP metrics (icp.cpp) and generalized ICP (gicp.cpp),
/// private to the module.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "facet/registration/icp.hpp"

namespace facet::registration::detail {

/// The element at position size / 2 in sorted order (0 for none); reorders `v` (the callers'
/// scratch, no copy).
inline double MedianInPlace(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// σ of a normal distribution from its median absolute value (MAD scale) [-].
inline constexpr double kMadToSigma = 1.4826;

/// IcpConfig::kernel_scale_m = 0: the kernel's scale from the residuals' median |r|, the usual
/// 95 %-efficiency constant (Huber 1.345, Tukey 4.685) times the MAD σ, at least 1 µm.
inline double AutoKernelScale(RobustKernel kernel, double median_abs_r) {
  const double c = kernel == RobustKernel::kTukey ? 4.685 : 1.345;
  return std::max(c * kMadToSigma * median_abs_r, 1e-6);
}

/// IcpConfig::kernel's weight of residual r at scale k > 0 [same unit as r].
inline double KernelWeight(RobustKernel kernel, double r, double k) {
  const double a = std::abs(r);
  switch (kernel) {
    case RobustKernel::kNone: return 1.0;
    case RobustKernel::kHuber: return a <= k ? 1.0 : k / a;
    case RobustKernel::kTukey: {
      if (a >= k) return 0.0;
      const double t = 1.0 - (a / k) * (a / k);
      return t * t;
    }
  }
  return 1.0;
}

}  // namespace facet::registration::detail
