// Opens report.html in headless Chromium (Debian's chromium, installed by scripts/install-deps.sh),
// lets the three.js viewer draw, and checks what a person would see: the viewer reports "ready",
// the page shows the run's counts, and the screenshot is not blank.
#include <gtest/gtest.h>
#include <png.h>

#include <cstdlib>
#include <map>

#include "facet/io/atomic_file.hpp"
#include "facet/io/pcd.hpp"
#include "facet/pipeline/run.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"
#include "support/test_data.hpp"

namespace facet::pipeline {
namespace {

std::string Chromium() {
  if (const char* env = std::getenv("FACET_CHROMIUM"); env != nullptr && *env != '\0') return env;
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

// Headless Chromium on `page` with software WebGL; 4 s of virtual time for the viewer to draw.
int RunChromium(const std::string& chromium, const std::filesystem::path& profile, const std::string& action,
                const std::filesystem::path& page, const std::filesystem::path& log) {
  const std::string command = "timeout 120 " + chromium +
                              " --headless --no-sandbox --no-first-run --disable-dev-shm-usage"
                              " --enable-unsafe-swiftshader --use-angle=swiftshader --hide-scrollbars"
                              " --user-data-dir='" + profile.string() + "' --virtual-time-budget=4000"
                              " --window-size=1300,1000 " + action + " 'file://" + page.string() + "' > '" +
                              log.string() + "' 2>/dev/null";
  return std::system(command.c_str());
}

struct Rgb {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
};

Rgb ReadPngRgb(const std::filesystem::path& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Rgb out;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) return out;
  image.format = PNG_FORMAT_RGB;
  out.pixels.resize(PNG_IMAGE_SIZE(image));
  if (png_image_finish_read(&image, nullptr, out.pixels.data(), 0, nullptr) == 0) return {};
  out.width = image.width;
  out.height = image.height;
  return out;
}

std::string InnerTextOf(const std::string& dom, const std::string& id) {
  const std::string open = "id=\"" + id + "\">";
  const std::size_t at = dom.find(open);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + open.size();
  return dom.substr(begin, dom.find('<', begin) - begin);
}

TEST(ReportInBrowser, TheViewerDrawsTheSceneAndThePageShowsTheCounts) {
  const std::string chromium = Chromium();
  if (chromium.empty()) GTEST_SKIP() << "no chromium (scripts/install-deps.sh installs Debian's chromium)";
  const auto scratch = facet::testing::ScratchDir();
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  const Pose3 pose = sensor::CameraPose(sensor::RoomPath(room, 1).front());
  io::WritePcd(scratch / "room.pcd", sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(), pose, 3));
  const RunResult run = RunPipeline(scratch / "room.pcd", RunConfig{}, scratch / "out");
  ASSERT_TRUE(run.ok()) << run.ToJson().dump(2);
  const auto page = std::filesystem::absolute(scratch / "out" / "report.html");

  // One run: the DOM after the scripts ran on stdout, and a screenshot of the window.
  ASSERT_EQ(RunChromium(chromium, scratch / "profile",
                        "--dump-dom --screenshot='" + (scratch / "shot.png").string() + "'", page,
                        scratch / "dom.html"),
            0);
  const std::string dom = io::ReadWholeFile(scratch / "dom.html");
  ASSERT_NE(dom.find("data-viewer=\"ready\""), std::string::npos)
      << "the viewer did not report ready; its status: " << InnerTextOf(dom, "viewer-status");
  EXPECT_EQ(InnerTextOf(dom, "count-planes"), run.Find("planes")->summary["plane_count"].dump());
  EXPECT_EQ(InnerTextOf(dom, "count-polygons"), run.Find("polygons")->summary["polygons"].dump());
  EXPECT_EQ(InnerTextOf(dom, "count-triangles"), run.Find("polygons")->summary["triangles"].dump());
  const std::string status = InnerTextOf(dom, "viewer-status");
  EXPECT_NE(status.find(run.Find("polygons")->summary["triangles"].dump() + " triangles"), std::string::npos) << status;
  EXPECT_NE(dom.find("data-colour-mode=\"plane\""), std::string::npos);  // the mode buttons were built

  const Rgb shot = ReadPngRgb(scratch / "shot.png");
  ASSERT_GT(shot.width, 0u);
  // Not blank: the planes' colours fill part of the canvas. The page around it is white and grey,
  // so count saturated pixels and the distinct hues (in 12 bins) among them.
  std::size_t saturated = 0;
  std::map<int, std::size_t> hues;
  for (std::size_t i = 0; i + 2 < shot.pixels.size(); i += 3) {
    const int r = shot.pixels[i], g = shot.pixels[i + 1], b = shot.pixels[i + 2];
    const int hi = std::max({r, g, b}), lo = std::min({r, g, b});
    if (hi - lo < 90) continue;
    ++saturated;
    double h = hi == r ? (g - b) / double(hi - lo) : hi == g ? 2.0 + (b - r) / double(hi - lo) : 4.0 + (r - g) / double(hi - lo);
    if (h < 0) h += 6.0;
    ++hues[static_cast<int>(h * 2.0)];
  }
  const double share = static_cast<double>(saturated) / (static_cast<double>(shot.width) * shot.height);
  EXPECT_GT(share, 0.03) << "the screenshot is nearly colourless: the viewer drew nothing";
  std::size_t distinct = 0;
  for (const auto& [bin, count] : hues) distinct += count > saturated / 50 ? 1 : 0;
  EXPECT_GE(distinct, 3u) << "fewer than 3 plane colours visible";
}

}  // namespace
}  // namespace facet::pipeline
