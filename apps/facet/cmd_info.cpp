// facet info FILE: what a point file holds.
#include <sstream>

#include "cli_common.hpp"
#include "facet/io/cloud_io.hpp"

namespace facet::cli {

void RegisterInfo(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("info", "format, points, organization, fields, bounding box of a point file");
  auto path = std::make_shared<std::string>();
  sub->add_option("FILE", *path, "point file (pcd, ply, xyz, csv, bin, 3d, xyz_label_conf, dat, png, tif)")
      ->required();
  auto json_flag = std::make_shared<bool>(false);  // read by main.cpp through the option
  sub->add_flag("--json", *json_flag, "print one JSON object");
  sub->callback([&action, path, json_flag] {
    action = [path]() -> CommandOutput {
      RequireInputFile(*path);
      const std::string format = io::FormatOf(*path);
      const PointCloud cloud = io::ReadCloud(*path);
      const std::size_t valid = cloud.CountValid();
      const BoundingBox box = cloud.Bounds();
      CommandOutput out;
      nlohmann::json bbox = nullptr;
      if (!box.empty())
        bbox = {{"min", {box.min.x(), box.min.y(), box.min.z()}}, {"max", {box.max.x(), box.max.y(), box.max.z()}}};
      out.json = {{"file", *path},
                  {"format", format},
                  {"points", cloud.size()},
                  {"width", cloud.width},
                  {"height", cloud.height},
                  {"organized", cloud.organized()},
                  {"fields", cloud.FieldNames()},
                  {"bbox", bbox},
                  {"invalid", cloud.size() - valid},
                  {"frame_id", cloud.frame_id}};
      std::ostringstream s;
      s << *path << ": " << format << ", " << cloud.size() << " points";
      if (cloud.organized()) s << " (organized " << cloud.width << "x" << cloud.height << ")";
      s << ", " << cloud.size() - valid << " invalid\n  fields:";
      for (const auto& f : cloud.FieldNames()) s << " " << f;
      if (!box.empty())
        s << "\n  bbox: [" << box.min.x() << ", " << box.min.y() << ", " << box.min.z() << "] .. [" << box.max.x()
          << ", " << box.max.y() << ", " << box.max.z() << "] m";
      out.summary = s.str();
      return out;
    };
  });
}

}  // namespace facet::cli
