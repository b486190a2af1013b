#pragma once
/// \file Classifier models as versioned text files.
///
/// The first line is `facet-classify-model VERSION`; this build writes and reads version
/// kModelVersion. Then one keyword line per setting of the feature spec (so apply computes the
/// features exactly as train did), then per scale the standardisation and per class its prior
/// and mixture components. Numbers are written with 17 significant digits (lossless).
#include <filesystem>
#include <string>
#include <string_view>

#include "facet/classify/classifier.hpp"

namespace facet::classify {

inline constexpr int kModelVersion = 1;

std::string FormatModel(const ClassifierModel& model);
/// Throws facet::FormatError naming `name` and the line: not a model file, another version, a
/// missing or malformed line, an invalid setting, a mixture that is not a valid density.
ClassifierModel ParseModel(std::string_view text, const std::string& name);

/// Written atomically; throws facet::IoError.
void SaveModel(const std::filesystem::path& path, const ClassifierModel& model);
/// Throws facet::IoError (unreadable) or facet::FormatError (see ParseModel).
ClassifierModel LoadModel(const std::filesystem::path& path);

}  // namespace facet::classify
