// facet convert IN OUT: between point formats, chosen by extension.
#include <chrono>

#include "cli_common.hpp"
#include "facet/io/cloud_io.hpp"

namespace facet::cli {

void RegisterConvert(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("convert", "convert a point file to another format (chosen by extension)");
  auto in = std::make_shared<std::string>();
  auto out_path = std::make_shared<std::string>();
  sub->add_option("IN", *in, "input point file")->required();
  sub->add_option("OUT", *out_path, "output point file (.pcd .ply .xyz .csv .bin .3d .png .tif)")->required();
  auto json_flag = std::make_shared<bool>(false);  // read by main.cpp through the option
  sub->add_flag("--json", *json_flag, "print one JSON object");
  sub->callback([&action, in, out_path, json_flag] {
    action = [in, out_path]() -> CommandOutput {
      const auto start = std::chrono::steady_clock::now();
      const std::string out_format = io::FormatOf(*out_path);  // fail on a bad extension before reading
      RequireInputFile(*in);
      const PointCloud cloud = io::ReadCloud(*in);
      io::WriteCloud(*out_path, cloud);
      CommandOutput out;
      out.json = {{"in", *in},
                  {"out", *out_path},
                  {"in_format", io::FormatOf(*in)},
                  {"out_format", out_format},
                  {"points", cloud.size()},
                  {"time_ms", MillisecondsSince(start)}};
      out.summary = *in + " -> " + *out_path + " (" + std::to_string(cloud.size()) + " points)";
      return out;
    };
  });
}

}  // namespace facet::cli
