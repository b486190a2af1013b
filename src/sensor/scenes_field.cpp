#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"
#include "facet/sensor/scenes.hpp"

namespace facet::sensor {
namespace {

using V3 = Eigen::Vector3d;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kGroundMargin_m = 3.0;  // ground beyond the rows, so a pitched camera sees ground

// One plant: a stem, three branches (thin cylinders) and eight leaves (small spheres).
void AddPlant(const FieldRowsConfig& c, double x, double y, std::uint32_t object_id, std::mt19937_64& rng,
              Scene& scene) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Labels labels{0, object_id, SurfaceClass::kVegetation};
  const double ground = FieldGroundHeight(c, x, y);
  const double height = c.plant_height_m * (0.8 + 0.4 * unit(rng));
  const double scale = height / 0.5;
  const V3 base(x, y, ground - 0.02);
  scene.cylinders.push_back(Cylinder{base, V3(x, y, ground + height), 0.008 * scale, true, labels});
  for (int b = 0; b < 3; ++b) {
    const double start_z = ground + height * (0.4 + 0.4 * unit(rng));
    const double azimuth = kTwoPi * unit(rng);
    const double elevation = (30.0 + 30.0 * unit(rng)) * std::numbers::pi / 180.0;
    const double length = (0.1 + 0.1 * unit(rng)) * scale;
    const V3 from(x, y, start_z);
    const V3 dir(std::cos(azimuth) * std::cos(elevation), std::sin(azimuth) * std::cos(elevation),
                 std::sin(elevation));
    scene.cylinders.push_back(Cylinder{from, from + length * dir, 0.004 * scale, true, labels});
  }
  for (int l = 0; l < 8; ++l) {
    const double azimuth = kTwoPi * unit(rng);
    const double radial = 0.12 * scale * std::sqrt(unit(rng));
    const double z = ground + height * (0.6 + 0.4 * unit(rng));
    scene.spheres.push_back(Sphere{V3(x + radial * std::cos(azimuth), y + radial * std::sin(azimuth), z),
                                   (0.02 + 0.02 * unit(rng)) * scale, labels});
  }
}

// Fence on both sides: posts (1.4 m, 4 cm radius) 1.5 m beyond the outer rows, two wires between them.
void AddFence(const FieldRowsConfig& c, double half_width, std::uint32_t object_id, Scene& scene) {
  if (c.fence_posts == 0) return;
  const Labels labels{0, object_id, SurfaceClass::kLinear};
  const double step = c.fence_posts > 1 ? c.row_length_m / (c.fence_posts - 1) : 0.0;
  for (const double y : {-half_width - 1.5, half_width + 1.5}) {
    for (std::uint32_t i = 0; i < c.fence_posts; ++i) {
      const double x = i * step;
      const double g = FieldGroundHeight(c, x, y);
      scene.cylinders.push_back(Cylinder{V3(x, y, g - 0.05), V3(x, y, g + 1.4), 0.04, true, labels});
      if (i == 0) continue;
      const double xp = x - step;
      const double gp = FieldGroundHeight(c, xp, y);
      for (const double h : {0.7, 1.2})
        scene.cylinders.push_back(Cylinder{V3(xp, y, gp + h), V3(x, y, g + h), 0.01, true, labels});
    }
  }
}

}  // namespace

void Validate(const FieldRowsConfig& c) {
  RequireConfig("FieldRowsConfig", c.fence_posts <= 1000, "fence_posts", c.fence_posts, "<= 1000");
  RequireConfig("FieldRowsConfig", c.rows >= 1 && c.rows <= 1000, "rows", c.rows, "in 1..1000");
  RequireConfig("FieldRowsConfig", c.row_length_m > 0 && c.row_length_m <= 1000, "row_length_m",
                c.row_length_m, "in (0, 1000]");
  RequireConfig("FieldRowsConfig", c.row_spacing_m > 0 && std::isfinite(c.row_spacing_m), "row_spacing_m",
                c.row_spacing_m, "> 0");
  RequireConfig("FieldRowsConfig", c.plant_spacing_m >= 0.01 && std::isfinite(c.plant_spacing_m),
                "plant_spacing_m", c.plant_spacing_m, ">= 0.01");
  RequireConfig("FieldRowsConfig", c.plant_height_m > 0 && std::isfinite(c.plant_height_m), "plant_height_m",
                c.plant_height_m, "> 0");
  RequireConfig("FieldRowsConfig", c.ground_amplitude_m >= 0 && std::isfinite(c.ground_amplitude_m),
                "ground_amplitude_m", c.ground_amplitude_m, ">= 0");
  RequireConfig("FieldRowsConfig", c.ground_wavelength_m > 0 && std::isfinite(c.ground_wavelength_m),
                "ground_wavelength_m", c.ground_wavelength_m, "> 0");
  RequireConfig("FieldRowsConfig", c.tile_m >= 0.05 && std::isfinite(c.tile_m), "tile_m", c.tile_m,
                ">= 0.05");
  RequireConfig("FieldRowsConfig", c.sensor_height_m > 0 && std::isfinite(c.sensor_height_m),
                "sensor_height_m", c.sensor_height_m, "> 0");
  RequireConfig("FieldRowsConfig", c.sensor_pitch_deg > -90 && c.sensor_pitch_deg < 90, "sensor_pitch_deg",
                c.sensor_pitch_deg, "in (-90, 90)");
  RequireConfig("FieldRowsConfig", c.max_step_m > 0 && std::isfinite(c.max_step_m), "max_step_m",
                c.max_step_m, "> 0");
}

double FieldGroundHeight(const FieldRowsConfig& c, double x, double y) {
  return c.ground_amplitude_m * std::sin(kTwoPi * x / c.ground_wavelength_m) *
         std::cos(kTwoPi * y / (1.3 * c.ground_wavelength_m));
}

Scene MakeFieldRows(const FieldRowsConfig& c) {
  Validate(c);
  Scene s;
  const double half_width = 0.5 * (c.rows - 1) * c.row_spacing_m;
  const double x0 = -kGroundMargin_m, x1 = c.row_length_m + kGroundMargin_m;
  const double y0 = -half_width - kGroundMargin_m, y1 = half_width + kGroundMargin_m;
  const auto nx = static_cast<std::uint32_t>(std::ceil((x1 - x0) / c.tile_m));
  const auto ny = static_cast<std::uint32_t>(std::ceil((y1 - y0) / c.tile_m));
  const double dx = (x1 - x0) / nx, dy = (y1 - y0) / ny;
  auto vertex = [&](std::uint32_t i, std::uint32_t j) {
    const double x = x0 + dx * i, y = y0 + dy * j;
    return V3(x, y, FieldGroundHeight(c, x, y));
  };
  const Labels ground{0, 1, SurfaceClass::kSurface};
  for (std::uint32_t i = 0; i < nx; ++i) {
    for (std::uint32_t j = 0; j < ny; ++j) {
      const V3 a = vertex(i, j), b = vertex(i + 1, j), cc = vertex(i + 1, j + 1), d = vertex(i, j + 1);
      s.polygons.push_back(MakePolygon({a, b, cc}, ground));
      s.polygons.push_back(MakePolygon({a, cc, d}, ground));
    }
  }
  std::mt19937_64 rng(c.layout_seed);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  std::uint32_t object_id = 2;
  for (std::uint32_t r = 0; r < c.rows; ++r) {
    const double y_row = -half_width + r * c.row_spacing_m;
    for (double x = 0.5 * c.plant_spacing_m; x < c.row_length_m; x += c.plant_spacing_m) {
      const double px = x + 0.25 * c.plant_spacing_m * jitter(rng);
      const double py = y_row + 0.03 * jitter(rng);
      AddPlant(c, px, py, object_id++, rng, s);
    }
  }
  AddFence(c, half_width, object_id, s);
  return s;
}

}  // namespace facet::sensor
