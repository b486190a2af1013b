#pragma once
/// \file The relations a knowledge file may use (seed 003 §3 and Facet's extensions), grouped so
/// that exactly one relation of each group holds for every plane (unary) or ordered pair of
/// planes (binary). Closed world per group: a relation observed between planes i and j demands
/// that (label i, label j) is one of that relation's facts; the wildcard label passes every
/// relation (the paper's `parallel(X, _) :- X == nofeature.` condition).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace facet::semantic {

enum class Relation : std::uint8_t {
  // orientation of one plane to the up axis (unary)
  kHorizontal,
  kVertical,
  kSlanted,
  // size of one plane from its points (unary; unknown without points)
  kSmall,
  kDoorSize,
  kLarge,
  // angle between two planes (binary, symmetric)
  kParallel,
  kOrthogonal,
  kOblique,
  // heights of the centroids along the up axis (binary): above and under are converses
  kAbove,
  kUnder,
  kEqualHeight,
};
inline constexpr std::size_t kRelationCount = 12;

enum class RelationGroup : std::uint8_t { kOrientation, kSize, kAngle, kHeight };
inline constexpr std::size_t kGroupCount = 4;

/// Prolog name: "horizontal", "vertical", "slanted", "small", "doorsize", "large", "parallel",
/// "orthogonal", "oblique", "above", "under", "equalheight".
std::string_view Name(Relation r);
/// The relation called `name`, nullopt when Facet does not know it.
std::optional<Relation> RelationNamed(std::string_view name);
RelationGroup GroupOf(Relation r);
/// 1 for the unary groups (orientation, size), 2 for the binary ones.
int Arity(Relation r);
/// The relation R' with R(a, b) ⇔ R'(b, a): itself for the symmetric ones, under for above.
Relation Converse(Relation r);
/// The relations of a group, in enum order.
std::array<Relation, 3> RelationsOf(RelationGroup g);
std::string_view Name(RelationGroup g);

}  // namespace facet::semantic
