#pragma once
/// \file Trajectories as TUM text files: one pose per line, "t tx ty tz qx qy qz qw" (time [s],
/// translation [m], unit quaternion), '#' comments. The simulator's poses.txt and `facet run`'s
/// trajectory.txt use it.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facet/core/pose.hpp"

namespace facet::io {

struct StampedPose {
  double time_s = 0.0;
  Pose3 pose;
};

/// Parses TUM lines. Throws FormatError naming `name` and the line for a malformed line, a
/// non-finite value or a quaternion far from unit length (|‖q‖ − 1| > 1e-3; near-unit ones are
/// normalised).
std::vector<StampedPose> ParseTumTrajectory(std::string_view text, const std::string& name);
std::vector<StampedPose> ReadTumTrajectory(const std::filesystem::path& path);
/// Nine significant digits.
std::string EncodeTumTrajectory(const std::vector<StampedPose>& poses);
/// EncodeTumTrajectory, written atomically.
void WriteTumTrajectory(const std::filesystem::path& path, const std::vector<StampedPose>& poses);

}  // namespace facet::io
