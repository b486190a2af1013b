#include "facet/classify/confusion.hpp"

#include <stdexcept>
#include <string>

#include "facet/classify/label_map.hpp"

namespace facet::classify {

ClassificationScores ScoreClassification(const std::vector<std::uint32_t>& predicted,
                                         const std::vector<std::uint32_t>& truth) {
  if (predicted.size() != truth.size())
    throw std::invalid_argument("ScoreClassification: " + std::to_string(predicted.size()) +
                                " predictions for " + std::to_string(truth.size()) + " ground-truth points");
  ClassificationScores s;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (predicted[i] > kClassCount)
      throw std::invalid_argument("ScoreClassification: point " + std::to_string(i) + " has class " +
                                  std::to_string(predicted[i]) + " (expected 0..3)");
    if (truth[i] < 1 || truth[i] > kClassCount) {
      ++s.ignored;
      continue;
    }
    ++s.counts[truth[i]][predicted[i]];
    ++s.evaluated;
  }
  std::uint64_t correct = 0;
  for (std::uint32_t c = 1; c <= kClassCount; ++c) {
    ClassScores cs;
    cs.class_id = c;
    for (std::uint32_t o = 0; o <= kClassCount; ++o) cs.truth += s.counts[c][o];
    for (std::uint32_t t = 1; t <= kClassCount; ++t) cs.predicted += s.counts[t][c];
    cs.correct = s.counts[c][c];
    if (cs.predicted > 0) cs.precision = static_cast<double>(cs.correct) / static_cast<double>(cs.predicted);
    if (cs.truth > 0) cs.recall = static_cast<double>(cs.correct) / static_cast<double>(cs.truth);
    s.unclassified += s.counts[c][0];
    correct += cs.correct;
    s.classes.push_back(cs);
  }
  if (s.evaluated > 0) s.accuracy = static_cast<double>(correct) / static_cast<double>(s.evaluated);
  return s;
}

}  // namespace facet::classify
