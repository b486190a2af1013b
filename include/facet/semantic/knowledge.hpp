#pragma once
/// \file The semantic net (seed 003 fig. 2) as user-editable knowledge: a file of Prolog facts.
///
/// Syntax (a subset of Prolog, so that the paper's clauses read the same):
///   % comment to the end of the line          /* block comment */
///   label(wall).                 declares an assignable label (lower-case atom)
///   wildcard(nofeature).         declares the label that passes every relation (at most one)
///   parallel(wall, wall).        a fact: planes labelled wall and wall may be parallel
///   vertical(door).              a unary fact: a door plane may be vertical
///   \+ parallel(door, wall).     a denial: documents a "not" arc of the net; asserting the
///                                same fact elsewhere is a contradiction
/// Relations: see relations_vocabulary.hpp. A relation group is used only when the file has a
/// fact of one of its relations; then every plane (pair) must satisfy the observed relation.
///
/// Errors (FormatError "FILE:LINE: ..."): syntax, rules (`:-`) and variables, unknown
/// relations, wrong arity, labels used but not declared, the wildcard in a fact, and
/// contradictions: a fact both asserted and denied, a symmetric fact without its converse
/// (parallel(a, b) needs parallel(b, a); above(a, b) needs under(b, a)), an angle fact that the
/// labels' orientations cannot produce (parallel(floor, wall) with horizontal(floor) and
/// vertical(wall)), and a label that no fact of a used unary group admits.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facet/semantic/relations_vocabulary.hpp"

namespace facet::semantic {

/// At most this many assignable labels (bit masks of 64 bits).
inline constexpr std::size_t kMaxLabels = 64;
using LabelMask = std::uint64_t;

/// The compiled net. Label ids index `labels`; the wildcard has id labels.size().
struct Knowledge {
  std::string source;               ///< file name (or "<default>") for messages
  std::vector<std::string> labels;  ///< assignable labels, in declaration order
  std::string wildcard;             ///< empty: no plane may be left unlabelled
  std::array<bool, kGroupCount> group_used{};
  /// unary[r][a]: label a admitted by unary relation r. binary[r][a]: mask of labels b with r(a, b).
  std::array<LabelMask, kRelationCount> unary{};
  std::array<std::vector<LabelMask>, kRelationCount> binary;

  std::size_t LabelCount() const { return labels.size(); }
  std::size_t WildcardId() const { return labels.size(); }
  /// Id of `name`, or -1 (the wildcard gives WildcardId()).
  int LabelId(std::string_view name) const;
  /// labels[id], or the wildcard for WildcardId().
  const std::string& LabelName(std::size_t id) const;
  bool Holds(Relation r, std::size_t a) const { return (unary[static_cast<std::size_t>(r)] >> a) & 1U; }
  bool Holds(Relation r, std::size_t a, std::size_t b) const {
    return (binary[static_cast<std::size_t>(r)][a] >> b) & 1U;
  }
  bool Uses(Relation r) const { return group_used[static_cast<std::size_t>(GroupOf(r))]; }
};

/// Parses knowledge text; `source` names it in errors. Throws FormatError.
Knowledge ParseKnowledge(std::string_view text, const std::string& source);
/// Reads and parses a file. Throws IoError / FormatError.
Knowledge LoadKnowledge(const std::filesystem::path& path);
/// Seed 003 fig. 2 as shipped in config/knowledge/indoor.pl (compiled into the library).
const Knowledge& DefaultKnowledge();
/// The text of config/knowledge/indoor.pl as compiled into the library.
std::string_view DefaultKnowledgeText();

}  // namespace facet::semantic
