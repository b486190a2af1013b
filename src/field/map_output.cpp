// Heat-map PNGs and CSV tables of the column maps.
#include "facet/field/map_output.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "facet/io/atomic_file.hpp"

namespace facet::field {
namespace {

// Piecewise-linear ramp: dark blue → blue → green → yellow → red.
std::array<std::uint8_t, 3> Ramp(double t) {
  static constexpr std::array<std::array<double, 3>, 5> kStops{
      {{0, 0, 96}, {0, 96, 255}, {0, 200, 80}, {255, 230, 0}, {230, 20, 0}}};
  t = std::clamp(t, 0.0, 1.0) * (kStops.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(t), kStops.size() - 2);
  const double f = t - static_cast<double>(i);
  std::array<std::uint8_t, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(std::lround(kStops[i][k] + f * (kStops[i + 1][k] - kStops[i][k])));
  return c;
}

}  // namespace

io::RgbImage HeatMap(const std::vector<float>& values, std::uint32_t nx, std::uint32_t ny, double max_value,
                     std::uint32_t scale) {
  if (values.size() != std::size_t{nx} * ny || values.empty() || scale < 1 || scale > 16)
    throw std::invalid_argument("HeatMap: " + std::to_string(values.size()) + " values for " +
                                std::to_string(nx) + "x" + std::to_string(ny) + " at scale " +
                                std::to_string(scale));
  if (!(max_value > 0)) {
    max_value = 0;
    for (float v : values)
      if (std::isfinite(v)) max_value = std::max(max_value, static_cast<double>(v));
    if (max_value <= 0) max_value = 1;
  }
  io::RgbImage image;
  image.width = nx * scale;
  image.height = ny * scale;
  image.rgb.assign(std::size_t{image.width} * image.height * 3, 0);
  for (std::uint32_t py = 0; py < image.height; ++py)
    for (std::uint32_t px = 0; px < image.width; ++px) {
      const std::uint32_t c = px / scale, r = ny - 1 - py / scale;  // y up
      const float v = values[std::size_t{r} * nx + c];
      if (!std::isfinite(v)) continue;
      const auto rgb = Ramp(v / max_value);
      std::copy(rgb.begin(), rgb.end(),
                image.rgb.begin() + static_cast<std::ptrdiff_t>((std::size_t{py} * image.width + px) * 3));
    }
  return image;
}

std::string ColumnsCsv(const voxel::ColumnMaps& m) {
  std::ostringstream out;
  out.precision(6);
  out << "x_m,y_m,ground_z_m,height_m,density,plant_voxels,volume_m3\n";
  const double s = m.voxel_size_m;
  for (std::uint32_t r = 0; r < m.ny; ++r)
    for (std::uint32_t c = 0; c < m.nx; ++c) {
      const std::size_t i = std::size_t{r} * m.nx + c;
      if (m.ground_key_z[i] == voxel::kNoVoxel && m.plant_voxels[i] == 0) continue;
      out << (m.x0 + static_cast<double>(c) + 0.5) * s << ',' << (m.y0 + static_cast<double>(r) + 0.5) * s
          << ',';
      if (m.ground_key_z[i] != voxel::kNoVoxel) out << (m.ground_key_z[i] + 1) * s;
      out << ',' << m.height_m[i] << ',' << m.density[i] << ',' << m.plant_voxels[i] << ','
          << m.plant_voxels[i] * s * s * s << '\n';
    }
  return out.str();
}

std::vector<std::filesystem::path> WriteColumnMaps(const std::filesystem::path& dir,
                                                   const voxel::ColumnMaps& m) {
  std::vector<std::filesystem::path> files{dir / "height.png", dir / "density.png", dir / "columns.csv"};
  if (m.nx > 0 && m.ny > 0) {
    io::WriteFileAtomically(files[0], io::EncodePngRgb(HeatMap(m.height_m, m.nx, m.ny, 0.0)));
    io::WriteFileAtomically(files[1], io::EncodePngRgb(HeatMap(m.density, m.nx, m.ny, 1.0)));
  } else {
    files.erase(files.begin(), files.begin() + 2);  // nothing mapped: no pictures
  }
  io::WriteFileAtomically(files.back(), ColumnsCsv(m));
  return files;
}

}  // namespace facet::field
