#pragma once
/// \file A test cloud of the registration tests: an n×n grid of points `spacing` apart at z = 2,
/// flat (one plane: degenerate for ICP) or with a smooth bump (well constrained).
#include <cmath>
#include <cstdint>

#include "facet/core/point_cloud.hpp"

namespace facet::registration {

inline PointCloud SheetCloud(int n, double spacing, bool flat) {
  PointCloud c;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = i * spacing, y = j * spacing;
      const double z = flat ? 2.0 : 2.0 + 0.3 * std::sin(3 * x) * std::cos(2 * y);
      c.points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
  c.width = static_cast<std::uint32_t>(c.size());
  return c;
}

}  // namespace facet::registration
