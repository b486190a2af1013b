// Compiles parsed clauses into a Knowledge and checks it for contradictions.
#include "facet/semantic/knowledge.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "facet/core/error.hpp"
#include "knowledge_detail.hpp"

namespace facet::semantic {

namespace {

using detail::Clause;
using FactKey = std::tuple<Relation, std::size_t, std::size_t>;  // (r, a, b); b = 0 for unary

std::string FactText(const Knowledge& k, const FactKey& f) {
  const auto [r, a, b] = f;
  std::string s = std::string(Name(r)) + "(" + k.LabelName(a);
  if (Arity(r) == 2) s += ", " + k.LabelName(b);
  return s + ")";
}

std::string KnownRelations() {
  std::string s;
  for (std::size_t k = 0; k < kRelationCount; ++k) {
    if (k) s += ", ";
    s += Name(static_cast<Relation>(k));
  }
  return s;
}

void Declare(Knowledge& k, const Clause& c, std::map<std::string, std::size_t>& declared_on) {
  if (c.denied) throw FormatError::AtLine(k.source, c.line, "'\\+' cannot deny a " + c.name + " declaration");
  if (c.args.size() != 1)
    throw FormatError::AtLine(k.source, c.line, c.name + " takes one label, got " + std::to_string(c.args.size()));
  const std::string& name = c.args[0];
  if (const auto it = declared_on.find(name); it != declared_on.end())
    throw FormatError::AtLine(k.source, c.line,
                              "label '" + name + "' is already declared on line " + std::to_string(it->second));
  declared_on[name] = c.line;
  if (c.name == "wildcard") {
    if (!k.wildcard.empty())
      throw FormatError::AtLine(k.source, c.line, "a second wildcard '" + name + "' (already '" + k.wildcard + "')");
    k.wildcard = name;
  } else {
    if (k.labels.size() == kMaxLabels)
      throw FormatError::AtLine(k.source, c.line, "more than " + std::to_string(kMaxLabels) + " labels");
    k.labels.push_back(name);
  }
}

std::size_t LabelOf(const Knowledge& k, const Clause& c, const std::string& name) {
  if (name == k.wildcard)
    throw FormatError::AtLine(k.source, c.line,
                              "the wildcard '" + name + "' passes every relation; it cannot appear in a fact");
  const int id = k.LabelId(name);
  if (id < 0)
    throw FormatError::AtLine(k.source, c.line,
                              "unknown label '" + name + "' in " + c.name + "(...): declare it with label(" + name +
                                  ").");
  return static_cast<std::size_t>(id);
}

// Orientation classes that a binary angle relation can hold between (unary relations, any order).
bool AngleFits(Relation angle, Relation oa, Relation ob) {
  if (oa == Relation::kSlanted || ob == Relation::kSlanted) return true;
  const bool ha = oa == Relation::kHorizontal, hb = ob == Relation::kHorizontal;
  switch (angle) {
    case Relation::kParallel: return ha == hb;          // hh or vv
    case Relation::kOrthogonal: return !(ha && hb);     // hv, vh, vv
    case Relation::kOblique: return !ha && !hb;         // vv only
    default: return true;
  }
}

void CheckContradictions(const Knowledge& k, const std::map<FactKey, std::size_t>& asserted,
                         const std::map<FactKey, std::size_t>& denied) {
  for (const auto& [fact, line] : denied)
    if (const auto it = asserted.find(fact); it != asserted.end())
      throw FormatError::AtLine(k.source, std::max(line, it->second),
                                "contradiction: " + FactText(k, fact) + " is asserted on line " +
                                    std::to_string(it->second) + " and denied on line " + std::to_string(line));
  std::vector<std::pair<std::size_t, FactKey>> by_line;  // report the first offending line first
  for (const auto& [fact, line] : asserted) by_line.emplace_back(line, fact);
  std::sort(by_line.begin(), by_line.end());
  for (const auto& [line, fact] : by_line) {
    const auto [r, a, b] = fact;
    if (Arity(r) != 2) continue;
    const FactKey converse{Converse(r), b, a};
    if (!asserted.contains(converse))
      throw FormatError::AtLine(k.source, line,
                                "contradiction: " + FactText(k, fact) + " needs its converse " +
                                    FactText(k, converse) +
                                    (Converse(r) == r ? " (" + std::string(Name(r)) + " is symmetric)" : ""));
    if (GroupOf(r) == RelationGroup::kAngle && k.group_used[static_cast<std::size_t>(RelationGroup::kOrientation)]) {
      bool fits = false;
      for (const Relation oa : RelationsOf(RelationGroup::kOrientation))
        for (const Relation ob : RelationsOf(RelationGroup::kOrientation))
          fits = fits || (k.Holds(oa, a) && k.Holds(ob, b) && AngleFits(r, oa, ob));
      if (!fits)
        throw FormatError::AtLine(k.source, line,
                                  "contradiction: no orientation admitted for " + k.LabelName(a) + " and " +
                                      k.LabelName(b) + " lets two such planes be " + std::string(Name(r)));
    }
  }
  for (const RelationGroup g : {RelationGroup::kOrientation, RelationGroup::kSize}) {
    if (!k.group_used[static_cast<std::size_t>(g)]) continue;
    for (std::size_t a = 0; a < k.LabelCount(); ++a) {
      bool admitted = false;
      for (const Relation r : RelationsOf(g)) admitted = admitted || k.Holds(r, a);
      if (!admitted) {
        std::string names;
        for (const Relation r : RelationsOf(g)) {
          if (!names.empty()) names += '/';
          names += Name(r);
        }
        throw FormatError::InFile(k.source, "contradiction: label '" + k.LabelName(a) + "' has no " +
                                                std::string(Name(g)) + " fact (" + names +
                                                ") although the file uses that group: no plane could take it");
      }
    }
  }
}

}  // namespace

int Knowledge::LabelId(std::string_view name) const {
  for (std::size_t k = 0; k < labels.size(); ++k)
    if (labels[k] == name) return static_cast<int>(k);
  if (!wildcard.empty() && name == wildcard) return static_cast<int>(WildcardId());
  return -1;
}

const std::string& Knowledge::LabelName(std::size_t id) const { return id < labels.size() ? labels[id] : wildcard; }

Knowledge ParseKnowledge(std::string_view text, const std::string& source) {
  const std::vector<Clause> clauses = detail::ParseClauses(text, source);
  Knowledge k;
  k.source = source;
  std::map<std::string, std::size_t> declared_on;
  for (const Clause& c : clauses)
    if (c.name == "label" || c.name == "wildcard") Declare(k, c, declared_on);
  if (k.labels.empty()) throw FormatError::InFile(source, "no label declared (write label(wall). etc.)");
  for (auto& table : k.binary) table.assign(k.LabelCount(), 0);

  std::map<FactKey, std::size_t> asserted, denied;
  for (const Clause& c : clauses) {
    if (c.name == "label" || c.name == "wildcard") continue;
    const std::optional<Relation> r = RelationNamed(c.name);
    if (!r)
      throw FormatError::AtLine(source, c.line,
                                "unknown relation '" + c.name + "/" + std::to_string(c.args.size()) +
                                    "' (known: label, wildcard, " + KnownRelations() + ")");
    if (static_cast<int>(c.args.size()) != Arity(*r))
      throw FormatError::AtLine(source, c.line,
                                c.name + " takes " + std::to_string(Arity(*r)) + " label(s), got " +
                                    std::to_string(c.args.size()));
    const std::size_t a = LabelOf(k, c, c.args[0]);
    const std::size_t b = Arity(*r) == 2 ? LabelOf(k, c, c.args[1]) : 0;
    const FactKey key{*r, a, b};
    (c.denied ? denied : asserted).emplace(key, c.line);
    if (c.denied) continue;
    k.group_used[static_cast<std::size_t>(GroupOf(*r))] = true;
    const auto ri = static_cast<std::size_t>(*r);
    if (Arity(*r) == 1)
      k.unary[ri] |= LabelMask{1} << a;
    else
      k.binary[ri][a] |= LabelMask{1} << b;
  }
  CheckContradictions(k, asserted, denied);
  return k;
}

Knowledge LoadKnowledge(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open knowledge file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read error");
  return ParseKnowledge(text.str(), path.string());
}

const Knowledge& DefaultKnowledge() {
  static const Knowledge k = ParseKnowledge(DefaultKnowledgeText(), "config/knowledge/indoor.pl");
  return k;
}

}  // namespace facet::semantic
