#pragma once
/// \file kProjective's coarse-to-fine near phase (private to the module): a pyramid of the source
/// as KinectFusion's projective ICP runs it (Newcombe et al. 2011 §3.5: three levels, coarse to
/// fine). Level 0 is every (reduced) source point; level l + 1 keeps every kSourceLevelStride-th
/// point of level l, as an image pyramid halves both axes. The near phase starts on the coarsest
/// level and moves one level finer whenever the phase would have settled there (the tolerances, a
/// cycle, or the χ² stop at kCoarseLevelChi2: a step within that level's own noise; the normal
/// matrix grows with the points, so a level's χ² for a given step is 1/kSourceLevelStride of the
/// next finer level's, and a coarse level stops at a larger step); only level 0 settles the run. The target (its pixels, patch planes and their cache) is the same on
/// every level, so the coarse iterations' planes are the fine ones.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace facet::registration::detail {

/// Each coarser level keeps every this-many-th point of the next finer [-]: a halving of both image axes.
inline constexpr std::size_t kSourceLevelStride = 4;

/// A coarse level is left once a step lowers χ² (in units of the residual variance) by less than
/// this [-]: the step is then within one standard deviation of that level's estimate (Δχ² = 1 bounds
/// a parameter's 68 % interval; Press et al., Numerical Recipes, 3rd ed., §15.6), which the level
/// cannot resolve. A coarse level cannot reach the full level's stop (0.1): where the depth noise
/// exceeds the pixel spacing (the simulated Kinect pair), its steps dither with χ² 0.2–1.4 on 5 k
/// points, as each step re-draws the pixels of the points it moves across a pixel border.
inline constexpr double kCoarseLevelChi2 = 1.0;

class SourceLevels {
 public:
  /// At most `levels` (>= 1) levels of `fine` (which must outlive this), a coarser one only while it
  /// keeps at least `min_points`; one level (level 0 = `fine`) when `fine` is too small.
  SourceLevels(const std::vector<Eigen::Vector3d>& fine, std::size_t levels, std::size_t min_points)
      : fine_(fine) {
    const std::vector<Eigen::Vector3d>* finer = &fine;
    for (std::size_t l = 1; l < levels; ++l) {
      const std::size_t kept = (finer->size() + kSourceLevelStride - 1) / kSourceLevelStride;
      if (kept < min_points) break;
      std::vector<Eigen::Vector3d> level;
      level.reserve(kept);
      for (std::size_t i = 0; i < finer->size(); i += kSourceLevelStride) level.push_back((*finer)[i]);
      coarse_.push_back(std::move(level));
      finer = &coarse_.back();
    }
  }
  SourceLevels(const SourceLevels&) = delete;  // coarse_'s levels are read through pointers while built
  SourceLevels& operator=(const SourceLevels&) = delete;

  /// The coarsest level's index (0: the source alone).
  std::size_t coarsest() const { return coarse_.size(); }
  /// Level `l` <= coarsest(): every kSourceLevelStride^l-th source point.
  const std::vector<Eigen::Vector3d>& at(std::size_t l) const { return l == 0 ? fine_ : coarse_[l - 1]; }

 private:
  const std::vector<Eigen::Vector3d>& fine_;
  std::vector<std::vector<Eigen::Vector3d>> coarse_;
};

}  // namespace facet::registration::detail
