#pragma once
/// \file Seed 003 §3: a labelling of the planes consistent with the semantic net, the fewest
/// planes left `nofeature` when none exists (the paper's comb clauses). Facet's own solver:
/// depth-first search with forward checking over bit-mask domains, most-constrained plane
/// first, branch and bound on the number of wildcard planes, bounded by a node budget.
#include <cstdint>
#include <string>
#include <vector>

#include "facet/semantic/knowledge.hpp"
#include "facet/semantic/relations.hpp"

namespace facet::semantic {

/// What "fewest nofeature" counts: planes (the paper's comb clauses) or their points.
enum class WildcardCost : std::uint8_t { kPlanes, kPoints };

struct LabellingConfig {
  WildcardCost cost = WildcardCost::kPlanes;  ///< kPoints: a large plane is dropped only to keep more points
  std::size_t max_nodes = 2'000'000;  ///< search nodes before giving up (status kSearchLimit)
  std::size_t max_labellings = 16;    ///< equally good labellings returned (ranked); all are counted
  std::size_t max_planes = 512;       ///< more planes: status kTooManyPlanes (bounds memory, n² tables)
};

enum class LabellingStatus : std::uint8_t {
  kOk,             ///< one best labelling
  kAmbiguous,      ///< several equally good labellings (all have the fewest wildcards)
  kNoPlanes,       ///< zero planes: nothing to label
  kInconsistent,   ///< no labelling exists (only without a wildcard label)
  kSearchLimit,    ///< max_nodes reached: the labellings found so far, not proven best
  kTooManyPlanes,  ///< more than max_planes
};
/// "ok", "ambiguous", "no_planes", "inconsistent", "search_limit", "too_many_planes".
std::string ToString(LabellingStatus s);

struct Labelling {
  std::vector<std::size_t> labels;    ///< label id per plane (Knowledge::WildcardId() = wildcard)
  std::size_t wildcards = 0;          ///< planes labelled with the wildcard
  std::size_t wildcard_points = 0;    ///< their points (ranking: fewer first)
};

struct LabellingResult {
  LabellingStatus status = LabellingStatus::kOk;
  /// The best labellings, ranked: fewest wildcard points first, then lexicographic label ids.
  std::vector<Labelling> labellings;
  std::size_t equally_good = 0;  ///< how many labellings share the least wildcard cost (≥ labellings.size())
  std::size_t nodes = 0;         ///< search nodes visited
};

/// Labels the planes whose relations are `relations` (point counts from `planes`, for ranking).
LabellingResult SolveLabelling(const Knowledge& knowledge, const CompiledRelations& relations,
                               const std::vector<PlaneObservation>& planes, const LabellingConfig& config = {});

/// CompileRelations + SolveLabelling.
LabellingResult LabelPlanes(const Knowledge& knowledge, const std::vector<PlaneObservation>& planes,
                            const RelationConfig& relation_config = {}, const LabellingConfig& config = {});

/// Per-plane and per-pair masks of admissible labels, as the solver uses them.
struct ConstraintTables {
  std::size_t n = 0, labels = 0;
  std::vector<LabelMask> unary;  ///< [i]
  std::vector<LabelMask> pair;   ///< [(i·n + j)·labels + a]: labels of j admitted when i has label a
};
ConstraintTables BuildTables(const Knowledge& knowledge, const CompiledRelations& relations);

}  // namespace facet::semantic
