// The planes benchmark: Facet's plane extraction and its peers on the same frames, in one
// process, rounds interleaved (frame by frame, method by method), medians reported. Run it pinned
// to one core (`taskset -c 0`), as scripts/bench-planes.sh does. Writes planes.md and planes.json.
//
//   facet_bench_planes [--out DIR] [--rounds N] [--no-real] [--only SUBSTRING[,SUBSTRING...]]
//                      [--dump-frames DIR] [--external NAME=DIR]
//
// --dump-frames writes the organized frames as DIR/frame_KK.raw (uint32 width, height, then
// float32 x y z per pixel, NaN invalid; little-endian) with DIR/index.txt, and exits: a peer
// that cannot be linked here (CAPE) is run on them by its own driver, which writes
// DIR/<peer>/frame_KK.labels (uint32 per pixel) and DIR/<peer>/frame_KK.json
// ({"process_ms_median": ...}). --external NAME=DIR then adds those results as method NAME.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "facet/evaluation/segcomp.hpp"
#include "facet/io/atomic_file.hpp"
#include "../report.hpp"
#include "method.hpp"

namespace facet::bench {
namespace {

struct Quality {
  std::size_t truth_regions = 0;
  std::size_t correct = 0;
  std::size_t planes = 0;  ///< regions with at least 1 % of the valid points
  double explained = 0.0;  ///< share of valid points with a plane label
};

Quality Assess(const BenchFrame& frame, const std::vector<std::uint32_t>& labels) {
  Quality q;
  const std::size_t valid = frame.cloud.CountValid();
  std::map<std::uint32_t, std::size_t> size;
  std::size_t explained = 0;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] != 0 && frame.cloud.IsValid(i)) {
      ++size[labels[i]];
      ++explained;
    }
  for (const auto& [l, n] : size)
    if (n * 100 >= valid) ++q.planes;
  q.explained = valid ? static_cast<double>(explained) / static_cast<double>(valid) : 0.0;
  if (frame.truth.empty()) return q;
  std::map<std::uint32_t, std::size_t> truth_size;
  for (std::uint32_t t : frame.truth)
    if (t != 0) ++truth_size[t];
  std::vector<std::uint32_t> truth = frame.truth;
  for (auto& t : truth)
    if (t != 0 && truth_size[t] < frame.min_truth_points) t = 0;
  evaluation::SegCompConfig config;
  config.compute_angles = false;
  const auto r = evaluation::CompareSegmentations(labels, truth, nullptr, config);
  q.truth_regions = r.truth_regions;
  q.correct = r.correct;
  return q;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Cell {
  std::vector<double> times;
  Quality quality;
  bool ran = false;
};

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void DumpFrames(const std::vector<BenchFrame>& frames, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::string index;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const PointCloud& c = frames[f].cloud;
    if (!c.organized()) continue;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%02zu.raw", f);
    io::WriteAtomically(dir / name, [&](std::ostream& o) {
      const std::uint32_t wh[2] = {c.width, c.height};
      o.write(reinterpret_cast<const char*>(wh), sizeof wh);
      for (const Eigen::Vector3f& p : c.points) o.write(reinterpret_cast<const char*>(p.data()), 3 * sizeof(float));
    });
    index += std::string(name) + "\n";
  }
  io::WriteAtomically(dir / "index.txt", [&](std::ostream& o) { o << index; });
}

// A peer run outside this process on the dumped frames (see the file comment).
Method External(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw std::runtime_error("--external wants NAME=DIR, got " + spec);
  const std::string name = spec.substr(0, eq);
  const std::filesystem::path dir = std::filesystem::path(spec.substr(eq + 1)) / name;
  auto run = [dir](const BenchFrame& f) {
    MethodRun r;
    r.labels.assign(f.cloud.size(), 0);
    char stem[32];
    std::snprintf(stem, sizeof stem, "frame_%02zu", f.index);
    std::ifstream labels(dir / (std::string(stem) + ".labels"), std::ios::binary);
    std::ifstream meta(dir / (std::string(stem) + ".json"));
    if (!labels || !meta) {  // the peer's driver skipped or failed on this frame
      r.ran = false;
      return r;
    }
    labels.read(reinterpret_cast<char*>(r.labels.data()), static_cast<std::streamsize>(r.labels.size() * 4));
    if (!labels) throw std::runtime_error((dir / stem).string() + ".labels: wrong size");
    r.time_ms = nlohmann::json::parse(meta).at("process_ms_median").get<double>();
    return r;
  };
  return {name + " (own driver, same core)", true, false, run};
}

int Main(int argc, char** argv) {
  CLI::App app("Facet's plane extraction against its peers on the same frames");
  CommonOptions options;
  options.rounds = 7;
  AddCommonOptions(app, options);
  bool no_real = false;
  std::string only;
  std::filesystem::path dump;
  std::vector<std::string> external;
  app.add_flag("--no-real", no_real, "simulated frames only");
  app.add_option("--only", only,
                 "keep the methods whose name contains one of these comma-separated strings (and Facet's default)");
  app.add_option("--dump-frames", dump, "write the organized frames for an external peer's driver and exit");
  app.add_option("--external", external, "NAME=DIR: add a peer's results written into DIR/NAME/");
  CLI11_PARSE(app, argc, argv);
  const bool real = !no_real;
  const int rounds = options.rounds;
  const std::vector<BenchFrame> frames = LoadFrames(FACET_SHARED_DATA_DIR, real);
  if (!dump.empty()) {
    DumpFrames(frames, dump);
    return 0;
  }
  std::vector<Method> methods = FacetMethods();
  for (auto* peers : {&PclMethods, &Open3dMethods, &OpencvMethods})
    for (Method& m : peers()) methods.push_back(std::move(m));
  for (const std::string& spec : external) methods.push_back(External(spec));
  if (!only.empty()) {
    std::vector<std::string> keep;
    std::stringstream list(only);
    for (std::string part; std::getline(list, part, ',');) keep.push_back(part);
    std::erase_if(methods, [&](const Method& m) {
      if (m.name.rfind("facet grow (", 0) == 0) return false;
      return std::none_of(keep.begin(), keep.end(), [&](const std::string& k) { return m.name.find(k) != std::string::npos; });
    });
  }

  std::vector<std::vector<Cell>> cells(frames.size(), std::vector<Cell>(methods.size()));
  for (int round = 0; round <= rounds; ++round) {  // round 0: warm-up and quality
    for (std::size_t f = 0; f < frames.size(); ++f) {
      for (std::size_t m = 0; m < methods.size(); ++m) {
        const Method& method = methods[m];
        if (method.organized_only && !frames[f].cloud.organized()) continue;
        if (method.slow && round > 1) continue;  // seconds per frame: one timed run
        const MethodRun run = method.run(frames[f]);
        if (!run.ran) continue;
        Cell& c = cells[f][m];
        c.ran = true;
        if (round == 0) {
          c.quality = Assess(frames[f], run.labels);
          std::fprintf(stderr, "%-28s %-36s %9.2f ms\n", frames[f].name.c_str(), method.name.c_str(), run.time_ms);
        } else {
          c.times.push_back(run.time_ms);
        }
      }
    }
  }

  nlohmann::json json = nlohmann::json::array();
  std::ostringstream md;
  md << "| frame | method | median ms | × facet grow | correct / truth planes (T = 0.8) | planes ≥ 1 % | explained |\n"
     << "|---|---|---:|---:|---:|---:|---:|\n";
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const double base = Median(cells[f][0].times);
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const Cell& c = cells[f][m];
      if (!c.ran) continue;
      const double t = Median(c.times);
      const Quality& q = c.quality;
      const std::string truth =
          frames[f].truth.empty() ? "–" : std::to_string(q.correct) + " / " + std::to_string(q.truth_regions);
      md << "| " << frames[f].name << " | " << methods[m].name << " | " << Fixed(t, 2) << " | "
         << Fixed(base > 0 ? t / base : 0.0, 2) << " | " << truth << " | " << q.planes << " | "
         << Fixed(100.0 * q.explained, 1) << " % |\n";
      json.push_back({{"frame", frames[f].name},
                      {"points", frames[f].cloud.size()},
                      {"method", methods[m].name},
                      {"median_ms", t},
                      {"runs", c.times.size()},
                      {"ratio_to_facet_grow", base > 0 ? t / base : 0.0},
                      {"truth_regions", q.truth_regions},
                      {"correct", q.correct},
                      {"planes_1pct", q.planes},
                      {"explained", q.explained}});
    }
  }
  WriteReport(options, "planes", md.str(), json);
  return 0;
}

}  // namespace
}  // namespace facet::bench

int main(int argc, char** argv) { return facet::bench::Main(argc, argv); }
