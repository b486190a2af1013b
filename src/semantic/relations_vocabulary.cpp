#include "facet/semantic/relations_vocabulary.hpp"

namespace facet::semantic {

namespace {
constexpr std::array<std::string_view, kRelationCount> kNames = {
    "horizontal", "vertical", "slanted", "small",   "doorsize", "large",
    "parallel",   "orthogonal", "oblique", "above", "under",    "equalheight"};
}  // namespace

std::string_view Name(Relation r) { return kNames[static_cast<std::size_t>(r)]; }

std::optional<Relation> RelationNamed(std::string_view name) {
  for (std::size_t k = 0; k < kRelationCount; ++k)
    if (kNames[k] == name) return static_cast<Relation>(k);
  return std::nullopt;
}

RelationGroup GroupOf(Relation r) { return static_cast<RelationGroup>(static_cast<std::size_t>(r) / 3); }

int Arity(Relation r) {
  const RelationGroup g = GroupOf(r);
  return g == RelationGroup::kOrientation || g == RelationGroup::kSize ? 1 : 2;
}

Relation Converse(Relation r) {
  if (r == Relation::kAbove) return Relation::kUnder;
  if (r == Relation::kUnder) return Relation::kAbove;
  return r;
}

std::array<Relation, 3> RelationsOf(RelationGroup g) {
  const auto first = static_cast<std::uint8_t>(static_cast<std::uint8_t>(g) * 3);
  return {static_cast<Relation>(first), static_cast<Relation>(first + 1), static_cast<Relation>(first + 2)};
}

std::string_view Name(RelationGroup g) {
  switch (g) {
    case RelationGroup::kOrientation: return "orientation";
    case RelationGroup::kSize: return "size";
    case RelationGroup::kAngle: return "angle";
    case RelationGroup::kHeight: return "height";
  }
  return "?";
}

}  // namespace facet::semantic
