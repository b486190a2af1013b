// facet mesh IN -o RAW.ply: the raw mesh of an organized cloud (seed 001 §2.3).
#include <sstream>

#include "cli_common.hpp"
#include "facet/io/cloud_io.hpp"
#include "facet/io/ply.hpp"
#include "facet/polygon/model_io.hpp"
#include "facet/polygon/raw_mesh.hpp"

namespace facet::cli {

void RegisterMesh(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("mesh", "raw triangle mesh of an organized cloud: close grid neighbours connected");
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto config = std::make_shared<polygon::RawMeshConfig>();
  auto json_flag = std::make_shared<bool>(false);
  sub->add_option("IN", *input, "organized point file")->required();
  sub->add_option("-o,--output", *output, "mesh file (.ply or .obj)")->required();
  sub->add_option("--max-edge-relative", config->max_edge_relative,
                  "longest edge per metre of range (default 0.05)");
  sub->add_flag("--json", *json_flag, "print one JSON object");
  sub->callback([&action, input, output, config, json_flag] {  // json_flag: alive until parsing ends
    action = [input, output, config]() -> CommandOutput {
      RequireInputFile(*input);
      std::string ext = std::filesystem::path(*output).extension().string();
      for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (ext != ".ply" && ext != ".obj") throw UsageError(*output + ": the mesh is written as .ply or .obj");
      polygon::Validate(*config);
      const PointCloud cloud = io::ReadCloud(*input);
      if (!cloud.organized()) throw UsageError(*input + ": not an organized cloud (height 1); facet mesh needs a grid");
      const auto start = std::chrono::steady_clock::now();
      const TriangleMesh mesh = polygon::MeshOrganized(cloud, *config);
      const double ms = MillisecondsSince(start);
      if (ext == ".ply")
        io::WritePly(*output, mesh);
      else
        polygon::WriteObj(*output, mesh);
      CommandOutput out;
      out.json = {{"input", *input},         {"output", *output},
                  {"vertices", mesh.vertices.size()}, {"triangles", mesh.triangles.size()},
                  {"max_edge_relative", config->max_edge_relative}, {"time_ms", ms}};
      std::ostringstream s;
      s << *input << ": " << mesh.vertices.size() << " vertices, " << mesh.triangles.size() << " triangles in " << ms
        << " ms, wrote " << *output;
      out.summary = s.str();
      return out;
    };
  });
}

}  // namespace facet::cli
