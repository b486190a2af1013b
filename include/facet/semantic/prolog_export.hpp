#pragma once
/// \file The compiled labelling problem as a Prolog program in the style of seed 003 §3: the net's
/// facts, the wildcard conditions (`parallel(X, _) :- X == nofeature.`), the generated
/// `labeling(P0, …)` clause with the observed relations, the paper's `comb` clauses and
/// `consistent_labeling`. Running goal `facet_solve` prints "min_nofeature K" and then every
/// labelling with the fewest wildcards, one per line (labels separated by spaces), sorted;
/// `facet_all(K, S)` gives the same without printing.
#include <string>

#include "facet/semantic/knowledge.hpp"
#include "facet/semantic/relations.hpp"

namespace facet::semantic {

/// Throws std::invalid_argument for zero planes (a clause needs at least one variable).
std::string ExportProlog(const Knowledge& knowledge, const CompiledRelations& relations);

}  // namespace facet::semantic
