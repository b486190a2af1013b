#pragma once
/// \file Confusion matrix, per-class precision and recall, and accuracy of a classification.
#include <cstdint>
#include <optional>
#include <vector>

namespace facet::classify {

struct ClassScores {
  std::uint32_t class_id = 0;
  std::uint64_t truth = 0;      ///< points of this class in the ground truth (evaluated ones)
  std::uint64_t predicted = 0;  ///< points predicted as this class (among evaluated ones)
  std::uint64_t correct = 0;
  std::optional<double> precision;  ///< correct / predicted; empty when nothing was predicted
  std::optional<double> recall;     ///< correct / truth; empty when the class is absent
};

struct ClassificationScores {
  /// counts[t][p]: points of true class t (1..3) predicted as p (0 = unclassified, 1..3).
  std::uint64_t counts[4][4] = {};
  std::vector<ClassScores> classes;  ///< classes 1..3
  std::uint64_t evaluated = 0;       ///< points with a true class 1..3
  std::uint64_t ignored = 0;         ///< points whose true class is 0 (unmapped)
  std::uint64_t unclassified = 0;    ///< evaluated points predicted 0 (count as wrong)
  double accuracy = 0.0;             ///< correct / evaluated (0 when nothing is evaluated)
};

/// `predicted` and `truth` are class ids per point (same length, else std::invalid_argument);
/// predictions outside 0..3 are std::invalid_argument.
ClassificationScores ScoreClassification(const std::vector<std::uint32_t>& predicted,
                                         const std::vector<std::uint32_t>& truth);

}  // namespace facet::classify
