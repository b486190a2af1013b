// Writers of the map_server files (PGM + YAML) and the PNG preview of an occupancy grid.
#include <png.h>

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "facet/io/atomic_file.hpp"
#include "facet/scanmatch/occupancy_grid.hpp"

namespace facet::scanmatch {

std::string EncodeGreyPng(const std::vector<std::uint8_t>& pixels, int width, int height) {
  if (width <= 0 || height <= 0 || pixels.size() != std::size_t(width) * std::size_t(height))
    throw std::invalid_argument("EncodeGreyPng: " + std::to_string(pixels.size()) + " pixels for " +
                                std::to_string(width) + "x" + std::to_string(height));
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = png_uint_32(width);
  image.height = png_uint_32(height);
  image.format = PNG_FORMAT_GRAY;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, pixels.data(), width, nullptr))
    throw std::runtime_error(std::string("EncodeGreyPng: ") + image.message);
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&image, out.data(), &size, 0, pixels.data(), width, nullptr))
    throw std::runtime_error(std::string("EncodeGreyPng: ") + image.message);
  out.resize(size);
  return out;
}

void WriteOccupancyMap(const std::filesystem::path& pgm_path, const OccupancyGrid& grid,
                       const OccupancyGridConfig& config) {
  if (grid.status != GridStatus::kOk) throw std::invalid_argument("WriteOccupancyMap: the grid is empty or too large");
  const std::vector<std::uint8_t> image = MapImage(grid, config);
  std::string pgm = "P5\n# facet scanmatch occupancy grid\n" + std::to_string(grid.width) + " " +
                    std::to_string(grid.height) + "\n255\n";
  pgm.append(reinterpret_cast<const char*>(image.data()), image.size());
  io::WriteFileAtomically(pgm_path, pgm);
  std::ostringstream yaml;
  yaml.precision(9);
  yaml << "image: " << pgm_path.filename().string() << "\nresolution: " << grid.resolution_m << "\norigin: ["
       << grid.origin_world.x() << ", " << grid.origin_world.y() << ", 0.0]\nnegate: 0\noccupied_thresh: "
       << config.occupied_thresh << "\nfree_thresh: " << config.free_thresh << "\n";
  std::filesystem::path yaml_path = pgm_path, png_path = pgm_path;
  io::WriteFileAtomically(yaml_path.replace_extension(".yaml"), yaml.str());
  io::WriteFileAtomically(png_path.replace_extension(".png"), EncodeGreyPng(image, grid.width, grid.height));
}

}  // namespace facet::scanmatch
